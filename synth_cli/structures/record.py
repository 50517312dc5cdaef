"""The structure record: one serial kinematic structure as data."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

from ..chain import MDH_KEYS, Chain, Joint, Placement, is_joint_marker
from ..dof import TaskDoF


@dataclass(frozen=True)
class Structure:
    """name: library name (e.g. S4RRPR1) or a synth-own name of the same form;
    joints: MDH template, free entries are parameter names; free: names of rho (Chain.params
    order); bounds: (name, lower, upper) per free parameter (m or rad); ee_dof: '111001' etc."""

    name: str
    dof: TaskDoF
    joints: tuple[Joint, ...]
    free: tuple[str, ...]
    bounds: tuple[tuple[str, float, float], ...]
    ee_dof: str
    rank_deficient: bool = False   # passes translational and rotational rank only separately

    @property
    def types(self) -> str:
        return "".join(j.type.value for j in self.joints)

    def bounds_of(self, name: str) -> tuple[float, float]:
        for key, lo, hi in self.bounds:
            if key == name:
                return lo, hi
        raise KeyError(name)

    def chain(self, base: Placement = Placement(), ee: Placement = Placement(),
              nominal: Mapping[str, float] | None = None) -> Chain:
        return Chain(self.name, self.joints, base=base, ee=ee, nominal=dict(nominal or {}))

    def to_json(self) -> dict:
        joints = []
        for i, joint in enumerate(self.joints):
            entry = {"type": joint.type.value}
            for key in MDH_KEYS:
                value = getattr(joint, key)
                if key == joint.variable_key and (is_joint_marker(value) or value == 0.0):
                    value = f"q{i + 1}"
                entry[key] = value if isinstance(value, str) else _number(value)
            joints.append(entry)
        return {"name": self.name, "ee_dof": self.ee_dof, "joints": joints,
                "free": list(self.free)}


def _number(x: float) -> float:
    """Round-trip-stable numbers: multiples of pi/2 exactly as math gives them."""
    for k in range(-4, 5):
        if abs(x - k * math.pi / 2) < 1e-12:
            return k * math.pi / 2 if k else 0.0
    return x
