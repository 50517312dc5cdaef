"""Pinocchio model of an MDH chain: the external reference a user would pick instead of synth.

Each joint's placement in its parent frame is RotZ(beta) TransZ(b) RotX(alpha) TransX(a)
RotZ(theta0) TransZ(d0), where the constant part of the joint-variable entry carries the
offset; a revolute joint then turns about z (JointModelRZ), a prismatic one slides along z
(JointModelPZ). The base placement is folded into the first joint's placement, so gravity is
given in the world frame. Inertias come from delta by `delta_to_barycentric`.
"""

from __future__ import annotations

import numpy as np

from ..chain import JointType
from ..symbolic import delta_to_barycentric


def available() -> bool:
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return False
    return True


def _rot(axis: str, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _value(entry, rho: dict) -> float:
    if isinstance(entry, str):
        return rho.get(entry, 0.0)  # a joint marker ('q', 'q3') contributes 0
    return float(entry)


def joint_placement(joint, rho: dict) -> tuple[np.ndarray, np.ndarray]:
    """(R, p) of the joint frame at q = 0 in the parent link frame."""
    e = {k: _value(v, rho) for k, v in joint.entries().items()}
    theta = e["theta"] + (e["offset"] if joint.type is JointType.R else 0.0)
    d = e["d"] + (e["offset"] if joint.type is JointType.P else 0.0)
    r_b = _rot("z", e["beta"])
    rot = r_b @ _rot("x", e["alpha"]) @ _rot("z", theta)
    p = np.array([0.0, 0.0, e["b"]]) + r_b @ np.array([e["a"], 0.0, 0.0]) \
        + rot @ np.array([0.0, 0.0, d])
    return rot, p


def base_placement(placement, rho: dict) -> tuple[np.ndarray, np.ndarray]:
    e = {k: _value(v, rho) for k, v in placement.entries().items()}
    rot = _rot("z", e["yaw"]) @ _rot("y", e["pitch"]) @ _rot("x", e["roll"])
    return rot, np.array([e["x"], e["y"], e["z"]])


class PinocchioChain:
    """pin.Model of `chain` at kinematic parameters `rho` (in `chain.params` order)."""

    def __init__(self, chain, rho, gravity_mps2):
        import pinocchio as pin

        self._pin = pin
        values = dict(zip(chain.params, (float(x) for x in rho)))
        model = pin.Model()
        parent = 0
        r0, p0 = base_placement(chain.base, values)
        self.joint_ids = []
        for i, joint in enumerate(chain.joints):
            rot, p = joint_placement(joint, values)
            if i == 0:
                rot, p = r0 @ rot, p0 + r0 @ p
            jm = pin.JointModelRZ() if joint.type is JointType.R else pin.JointModelPZ()
            parent = model.addJoint(parent, jm, pin.SE3(rot, p), f"joint{i + 1}")
            model.appendBodyToJoint(parent, pin.Inertia.Zero(), pin.SE3.Identity())
            self.joint_ids.append(parent)
        model.gravity.linear = np.asarray(gravity_mps2, dtype=float)
        self.model = model
        self.data = model.createData()
        self.n = chain.n

    def set_delta(self, delta) -> None:
        pin, inertias = self._pin, self.model.inertias
        for i, jid in enumerate(self.joint_ids):
            mass, com, inertia = delta_to_barycentric(delta[10 * i:10 * i + 10])
            inertias[jid] = pin.Inertia(mass, com, inertia)

    def rnea_loop(self, qs, qds, qdds, out: np.ndarray) -> None:
        """out[s] = RNEA at sample s; qs, qds, qdds are sequences of (n,) rows."""
        rnea, model, data = self._pin.rnea, self.model, self.data
        for s in range(len(qs)):
            out[s] = rnea(model, data, qs[s], qds[s], qdds[s])
