"""The end-effector (tool) frame of a task: where `tool_offset_m` is given.

3T3R: the last joint frame moved by the offset. 2T1R and 3T1R: the last joint frame turned
into the task frame, then moved by the offset given in that frame: its z axis is the task's
rotation axis (the world z axis) and its x axis the frame's horizontal heading axis (the one
loop 2 compares with the task's yaw). For these structures the world vertical is constant in
the last joint frame, so the turn is one constant rotation R_align; with it the tool frame's
rotation equals the task's RotZ(yaw) wherever the heading matches, and the tool point lies in
the task's plane instead of off it when the last frame is turned against the task frame.
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache

import numpy as np

from ..chain import Placement, rpy_of
from ..dof import TaskDoF
from ..symbolic import build_model

UP = np.array([0.0, 0.0, 1.0])


def heading_axis(up) -> np.ndarray:
    """A unit vector perpendicular to `up`: the first coordinate axis with a horizontal part
    of at least 0.5, made horizontal."""
    up = np.asarray(up, dtype=float)
    for axis in np.eye(3):
        h = axis - (axis @ up) * up
        if np.linalg.norm(h) > 0.5:
            return h / np.linalg.norm(h)
    raise AssertionError("unreachable: two unit axes cannot both be near vertical")


@lru_cache(maxsize=64)
def _bare_fk(bare):
    """The forward kinematics of a chain (built once per chain: the SX graph of a chain costs
    some milliseconds, its evaluation microseconds)."""
    return build_model(bare).fk


def alignment(chain, rho, heading=None) -> np.ndarray:
    """R_align: columns (h, up x h, up) with `up` the world z axis in the last joint frame of
    `chain` (its end-effector placement ignored) at q = 0 and rho, and h the horizontal part
    of `heading` (default: `heading_axis(up)`), both in that frame."""
    bare = dataclasses.replace(chain, ee=Placement())
    _, t_ee = _bare_fk(bare)(np.zeros(chain.n), np.asarray(rho, dtype=float))
    up = np.asarray(t_ee.full())[:3, :3].T @ UP
    up /= np.linalg.norm(up)
    if heading is None:
        h = heading_axis(up)
    else:
        h = np.asarray(heading, dtype=float) - (np.dot(heading, up)) * up
        h /= np.linalg.norm(h)
    return np.column_stack([h, np.cross(up, h), up])


def tool_placement(chain, rho, dof: TaskDoF, offset_m) -> Placement:
    """The end-effector placement in the last joint frame for the task's DoF (module doc)."""
    offset = np.asarray(offset_m, dtype=float)
    if dof is TaskDoF.GENERAL:
        return Placement(x=offset[0], y=offset[1], z=offset[2])
    rot = alignment(chain, rho)
    p = rot @ offset
    roll, pitch, yaw = rpy_of(rot)
    return Placement(x=p[0], y=p[1], z=p[2], roll=roll, pitch=pitch, yaw=yaw)


def realign(ee: Placement, chain, rho, dof: TaskDoF) -> Placement:
    """The tool placement `ee` (loop 2's, aligned at the middle of rho's box) with its rotation
    aligned at `rho` and its origin kept. The same placement unless the world vertical in the
    last joint frame depends on rho (among the 2T1R and 3T1R structures only S4RPPP1, through
    its free alpha2 and theta2): then the tool frame's rotation is still the task's, its origin
    (the point loop 2 put on the path) too, but the offset's components in the tool frame
    differ from `tool_offset_m` (for a zero offset, as in the 3T1R example, nothing differs).
    The heading is the horizontal part of loop 2's heading axis, whose angle loop 2 matched."""
    if dof is TaskDoF.GENERAL:
        return ee
    rot = alignment(chain, rho, heading=ee.matrix()[:3, 0])
    if np.allclose(rot, ee.matrix()[:3, :3], rtol=0.0, atol=1e-12):
        return ee
    roll, pitch, yaw = rpy_of(rot)
    return Placement(x=ee.x, y=ee.y, z=ee.z, roll=roll, pitch=pitch, yaw=yaw)
