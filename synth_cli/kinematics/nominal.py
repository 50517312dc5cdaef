"""Nominal inertial parameters for loop 2: slender tubes along the links, scaled by rho.

Body i is a straight tube from O_i to O_{i+1} (the origin of the next joint frame at q = 0,
s_i = [0, 0, b] + RotZ(beta) [a, 0, 0] + RotZ(beta) RotX(alpha) [0, 0, d] with the entries of
joint i+1) of `mass_per_length_kg_m`, plus a point mass `joint_mass_kg` (the next drive) at its
far end; the last body reaches to the tool point and carries the payload. About O_i, a rod of
mass m = lambda l gives I = m/3 (l^2 E - s s^T), first moment m s / 2. Loop 3 replaces all of
this by catalog-based masses.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from ..chain import Chain
from ..symbolic.mdh import resolve, rot_x, rot_z


@dataclass(frozen=True)
class NominalLinks:
    mass_per_length_kg_m: float = 4.0
    joint_mass_kg: float = 0.5


def _delta(inertia: ca.SX, first_moment: ca.SX, mass) -> ca.SX:
    i = inertia
    return ca.vertcat(i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2], first_moment, mass)


def _point(mass, r: ca.SX) -> ca.SX:
    return _delta(mass * (ca.dot(r, r) * ca.SX.eye(3) - r @ r.T), mass * r, mass)


SMOOTHING_M = 0.01  # l = sqrt(s.s + eps^2): the mass must stay smooth where a link vanishes


def _rod(lam: float, s: ca.SX) -> ca.SX:
    length = ca.sqrt(ca.dot(s, s) + SMOOTHING_M**2)
    m = lam * length
    return _delta(m / 3 * (ca.dot(s, s) * ca.SX.eye(3) - s @ s.T), m * s / 2, m)


def link_segments(chain: Chain, rho: dict[str, ca.SX]) -> list[ca.SX]:
    """s_i (in frame i) for every body: towards the next joint, the last one to the tool."""
    segs = []
    for nxt in chain.joints[1:]:
        e = {k: resolve(v, rho) for k, v in nxt.entries().items()}
        d = e["d"]  # a P joint's travel (its marker resolves to 0) is not part of body i
        r_b = rot_z(e["beta"])
        segs.append(ca.vertcat(0, 0, e["b"]) + r_b @ ca.vertcat(e["a"], 0, 0)
                    + r_b @ rot_x(e["alpha"]) @ ca.vertcat(0, 0, d))
    ee = {k: resolve(v, rho) for k, v in chain.ee.entries().items()}
    segs.append(ca.vertcat(ee["x"], ee["y"], ee["z"]))
    return segs


def nominal_delta(chain: Chain, rho: ca.SX, payload_mass_kg: float, payload_com_m,
                  payload_inertia_kgm2, links: NominalLinks = NominalLinks()) -> ca.SX:
    """delta (10 n) as an SX expression of rho (in `chain.params` order)."""
    names = {name: rho[k] for k, name in enumerate(chain.params)}
    segs = link_segments(chain, names)
    parts = []
    for i, s in enumerate(segs):
        d = _rod(links.mass_per_length_kg_m, s)
        if i < len(segs) - 1:
            d = d + _point(links.joint_mass_kg, s)
        else:  # payload: the end-effector frame is frame n translated by s
            c = s + ca.DM(payload_com_m)
            ic = ca.DM(payload_inertia_kgm2)
            pl = _point(payload_mass_kg, c)
            d = d + pl + ca.vertcat(ic[0, 0], ic[0, 1], ic[0, 2], ic[1, 1], ic[1, 2], ic[2, 2],
                                    0, 0, 0, 0)
        parts.append(d)
    return ca.vertcat(*parts)
