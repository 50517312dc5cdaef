"""Names of structures: S<joints><sequence><k>, k running within the joint sequence.

Within a sequence, structures are ordered like the reference library's lists: joint by joint,
alpha in the order 0, pi/2, free and the theta of a prismatic joint in the order 0, free, pi/2
(the first joint by its placement). The library's own numbering is not reproducible from
rules everywhere; tests report how many names agree.
"""

from __future__ import annotations

import math

from ..dof import TaskDoF
from .kinematics import FREE, Spec

_ALPHA = {0.0: 0, 1.0: 1}
_THETA = {0.0: 0, 1.0: 2}
_BETA = {0: 0, 2: 1, 1: 2}   # first joint: vertical, along x (beta = pi), along y (beta = pi/2)


def _rank(value, table, free_rank) -> float:
    if value is FREE:
        return free_rank
    k = round(value / (math.pi / 2), 9)
    return table.get(k, 3 + (k % 4))


def order_key(template: tuple[Spec, ...]) -> tuple:
    key = []
    for i, s in enumerate(template):
        beta = -1 if s.beta is FREE else _BETA.get(round(s.beta / (math.pi / 2)) % 4, 3)
        key.append((0 if i else beta, _rank(s.alpha, _ALPHA, 2),
                    _rank(s.theta, _THETA, 1) if s.type == "P" else 0))
    return tuple(key)


def assign_names(dof: TaskDoF, rows) -> list[str]:
    """rows: (sequence, template, status) in emission order."""
    counters: dict[str, int] = {}
    out = []
    for seq, _template, _status in rows:
        counters[seq] = counters.get(seq, 0) + 1
        out.append(f"S{len(seq)}{seq}{counters[seq]}")
    return out
