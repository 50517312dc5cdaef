"""The optimized robot of a stored result as a synth Chain with numeric base and end effector."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..chain import MDH_KEYS, Chain, Joint, Placement, rpy_of
from .record import StructureResult


rpy = rpy_of  # (roll, pitch, yaw) of a rotation matrix, URDF's convention


def placement_of(t: np.ndarray | None) -> Placement:
    if t is None:
        return Placement()
    t = np.asarray(t)
    roll, pitch, yaw = rpy(t[:3, :3])
    return Placement(x=t[0, 3], y=t[1, 3], z=t[2, 3], roll=roll, pitch=pitch, yaw=yaw)


def joints_of(result: StructureResult) -> tuple[Joint, ...]:
    """The optimized chain's joints (the structure's, when no chain was stored)."""
    joints = (result.chain or result.structure)["joints"]
    return tuple(Joint(j["type"], **{k: j[k] for k in MDH_KEYS}) for j in joints)


def chain_of(result: StructureResult) -> tuple[Chain, np.ndarray]:
    """(chain, rho): the structure's joints with the stored rho; base and end effector numeric."""
    rho = dict(zip(result.rho_names, map(float, np.ravel(result.rho))))
    chain = Chain(result.name, joints_of(result), base=placement_of(result.base),
                  ee=placement_of(result.ee))
    chain = replace(chain, nominal={p: rho[p] for p in chain.params})
    return chain, np.array(chain.rho_vector())
