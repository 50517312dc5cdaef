"""MDH transforms as CasADi SX expressions (rotation and translation parts kept separate)."""

from __future__ import annotations

import math

import casadi as ca

from ..chain import Chain, Entry, Joint, JointType, Placement, is_joint_marker


def resolve(entry: Entry, rho: dict[str, ca.SX]) -> ca.SX | float:
    if isinstance(entry, str):
        return 0.0 if is_joint_marker(entry) else rho[entry]
    return entry


def cos_sin(a):
    """cos and sin; exact 0/1/-1 for numeric multiples of pi/2 (so structural zeros stay zero)."""
    if isinstance(a, (int, float)):
        k = round(a / (math.pi / 2))
        if abs(a - k * math.pi / 2) < 1e-12:
            return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[k % 4]
        return math.cos(a), math.sin(a)
    return ca.cos(a), ca.sin(a)


def rot_x(a) -> ca.SX:
    c, s = cos_sin(a)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def rot_y(a) -> ca.SX:
    c, s = cos_sin(a)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def rot_z(a) -> ca.SX:
    c, s = cos_sin(a)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def _is_zero(x) -> bool:
    return isinstance(x, float) and x == 0.0


def joint_transform(joint: Joint, q_i, rho) -> tuple[ca.SX, ca.SX]:
    """(R, p) of frame i in frame i-1 for one joint at joint coordinate q_i."""
    e = {k: resolve(v, rho) for k, v in joint.entries().items()}
    var = q_i + e["offset"]
    theta = e["theta"] + var if joint.type is JointType.R else e["theta"]
    d = e["d"] + var if joint.type is JointType.P else e["d"]
    # RotZ(beta) TransZ(b) RotX(alpha) TransX(a) RotZ(theta) TransZ(d)
    r_b = rot_z(e["beta"])
    r_ba = r_b @ rot_x(e["alpha"])
    rot = r_ba @ rot_z(theta)
    p = ca.vertcat(0, 0, e["b"]) + r_b @ ca.vertcat(e["a"], 0, 0) + rot @ ca.vertcat(0, 0, d)
    return rot, p


def placement_transform(pl: Placement, rho) -> tuple[ca.SX, ca.SX]:
    e = {k: resolve(v, rho) for k, v in pl.entries().items()}
    rot = rot_z(e["yaw"]) @ rot_y(e["pitch"]) @ rot_x(e["roll"])
    return rot, ca.vertcat(e["x"], e["y"], e["z"])


def link_transforms(chain: Chain, q, rho) -> list[tuple[ca.SX, ca.SX]]:
    return [joint_transform(j, q[i], rho) for i, j in enumerate(chain.joints)]


def homogeneous(rot, p) -> ca.SX:
    return ca.vertcat(ca.horzcat(rot, p), ca.horzcat(0, 0, 0, 1))
