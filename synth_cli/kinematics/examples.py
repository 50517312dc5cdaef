"""Hand-made structure records for tests and benchmarks (independent of the enumerator)."""

from __future__ import annotations

import math

from ..chain import Joint, JointType
from ..dof import TaskDoF
from ..structures import Structure

PI2 = math.pi / 2
R, P = JointType.R, JointType.P


def _structure(name, dof, joints, free, lo=-1.0, hi=1.0) -> Structure:
    return Structure(name=name, dof=dof, joints=tuple(joints), free=tuple(free),
                     bounds=tuple((f, lo, hi) for f in free), ee_dof=dof.mask)


def planar_rrr() -> Structure:
    """Three parallel vertical revolute axes; link lengths a2, a3 (the tool is the task's)."""
    return _structure("X3RRR", TaskDoF.PLANAR, [Joint(R, theta="q"), Joint(R, a="a2", theta="q"),
                                                 Joint(R, a="a3", theta="q")], ("a2", "a3"))


def scara_rrpr() -> Structure:
    """SCARA: two vertical revolute axes, a vertical prismatic joint, a vertical wrist."""
    return _structure("X4RRPR", TaskDoF.SCHOENFLIES, [
        Joint(R, theta="q"), Joint(R, a="a2", theta="q"), Joint(P, a="a3", d="q"),
        Joint(R, theta="q")], ("a2", "a3"))


def industrial_6r() -> Structure:
    """The industrial-like 6R of the paper's Table 1 with free d1, a2, a3, a4, d4, d6."""
    return _structure("X6RRRRRR", TaskDoF.GENERAL, [
        Joint(R, d="d1", theta="q"),
        Joint(R, alpha=-PI2, a="a2", theta="q", offset=-PI2),
        Joint(R, a="a3", theta="q"),
        Joint(R, alpha=-PI2, a="a4", theta="q", d="d4"),
        Joint(R, alpha=PI2, theta="q"),
        Joint(R, alpha=-PI2, theta="q", d="d6")], ("d1", "a2", "a3", "a4", "d4", "d6"))
