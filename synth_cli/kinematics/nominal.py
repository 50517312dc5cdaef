"""Nominal inertial parameters for loop 2: slender tubes along the links and the drives as
point masses, scaled by rho; the masses are NLP parameters, so one NLP serves every round.

The placement is loop 3's (`synth_cli/selection/space.py`, docs/drivetrain.md), with
0-based body i = link i+1:
- body i is a straight tube from O_i to O_{i+1} (the origin of the next joint frame at the
  next joint's q = 0 of the *candidate's* chain, s_i = [0, 0, b] + RotZ(beta) [a, 0, 0] +
  RotZ(beta) RotX(alpha) [0, 0, d] with the entries of joint i+1; for a prismatic joint d
  includes its offset and the travel-window shift c - mid that loop 2 moves into the offset)
  of linear density `mass_per_length_kg_m[i]`; the last body reaches to the tool point and
  carries the payload. About O_i, a rod of mass m = lambda l gives I = m/3 (l^2 E - s s^T),
  first moment m s / 2 (loop 3's tube adds the wall's radial inertia, which loop 2 ignores).
- the drive (motor and gear) of joint j+1, `joint_mass_kg[j]`, is a point mass at O_{j+1}, the
  far end of body j-1 (motor and gear of joint j sit at joint j on link j-1); the drive of
  joint 1 sits on the base and loads nothing, so `joint_mass_kg[0]` is unused.
Both fields take one float for all joints/links or a tuple with one value per joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..chain import Chain, JointType
from ..errors import ConfigError
from ..symbolic.mdh import resolve, rot_x, rot_z

PerJoint = float | tuple[float, ...]


@dataclass(frozen=True)
class NominalLinks:
    mass_per_length_kg_m: PerJoint = 4.0  # tube linear density of link i (0-based body i)
    joint_mass_kg: PerJoint = 0.5  # [j]: drive of joint j+1, at O_{j+1} on body j-1

    @staticmethod
    def _per_joint(value: PerJoint, n: int, key: str) -> np.ndarray:
        if isinstance(value, (int, float)):
            return np.full(n, float(value))
        out = np.asarray(value, dtype=float).reshape(-1)
        if out.size != n:
            raise ConfigError(f"NominalLinks: {key}: {out.size} values for {n} joints")
        if not np.all(np.isfinite(out)) or np.any(out < 0):
            raise ConfigError(f"NominalLinks: {key}: values must be finite and >= 0")
        return out

    def densities_kg_m(self, n: int) -> np.ndarray:
        return self._per_joint(self.mass_per_length_kg_m, n, "mass_per_length_kg_m")

    def drive_masses_kg(self, n: int) -> np.ndarray:
        return self._per_joint(self.joint_mass_kg, n, "joint_mass_kg")

    def vector(self, n: int) -> np.ndarray:
        """The NLP parameters: n densities, then n drive masses."""
        return np.concatenate([self.densities_kg_m(n), self.drive_masses_kg(n)])


def _delta(inertia: ca.SX, first_moment: ca.SX, mass) -> ca.SX:
    i = inertia
    return ca.vertcat(i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2], first_moment, mass)


def _point(mass, r: ca.SX) -> ca.SX:
    return _delta(mass * (ca.dot(r, r) * ca.SX.eye(3) - r @ r.T), mass * r, mass)


SMOOTHING_M = 0.01  # l = sqrt(s.s + eps^2): the mass must stay smooth where a link vanishes


def _rod(lam, s: ca.SX) -> ca.SX:
    length = ca.sqrt(ca.dot(s, s) + SMOOTHING_M**2)
    m = lam * length
    return _delta(m / 3 * (ca.dot(s, s) * ca.SX.eye(3) - s @ s.T), m * s / 2, m)


def link_segments(chain: Chain, rho: dict[str, ca.SX], travel_shift=None) -> list[ca.SX]:
    """s_i (in frame i) for every body: towards the next joint, the last one to the tool.
    travel_shift[j] (prismatic joints with a numeric offset): what loop 2 adds to joint j's
    offset in the candidate's chain; the next joint's q = 0 is taken there."""
    segs = []
    for j, nxt in enumerate(chain.joints[1:], start=1):
        e = {k: resolve(v, rho) for k, v in nxt.entries().items()}
        d = e["d"]  # a P joint's travel (its marker resolves to 0) is not part of body i
        if nxt.type is JointType.P and travel_shift is not None:
            d = d + e["offset"] + (travel_shift[j] if isinstance(nxt.offset, float) else 0.0)
        r_b = rot_z(e["beta"])
        segs.append(ca.vertcat(0, 0, e["b"]) + r_b @ ca.vertcat(e["a"], 0, 0)
                    + r_b @ rot_x(e["alpha"]) @ ca.vertcat(0, 0, d))
    ee = {k: resolve(v, rho) for k, v in chain.ee.entries().items()}
    segs.append(ca.vertcat(ee["x"], ee["y"], ee["z"]))
    return segs


def nominal_delta(chain: Chain, rho, payload_mass_kg: float, payload_com_m,
                  payload_inertia_kgm2, links: NominalLinks | ca.SX = NominalLinks(),
                  travel_shift=None) -> ca.SX:
    """delta (10 n) as an SX expression of rho (in `chain.params` order). `links` is a
    NominalLinks or a 2 n vector laid out as `NominalLinks.vector` (the NLP's parameters);
    `travel_shift` (n, optional): see `link_segments` (None: prismatic joints at q = 0 of
    `chain`)."""
    n = chain.n
    values = ([float(v) for v in links.vector(n)] if isinstance(links, NominalLinks)
              else links)
    lam, drive = values[:n], values[n:]
    names = {name: rho[k] for k, name in enumerate(chain.params)}
    segs = link_segments(chain, names, travel_shift)
    parts = []
    for i, s in enumerate(segs):
        d = _rod(lam[i], s)
        if i < len(segs) - 1:
            d = d + _point(drive[i + 1], s)
        else:  # payload: the end-effector frame is frame n translated by s
            # numbers, or symbols (the loop-2 keypoint functions take the payload as inputs)
            c = s + (payload_com_m if isinstance(payload_com_m, ca.SX) else ca.DM(payload_com_m))
            ic = payload_inertia_kgm2 if isinstance(payload_inertia_kgm2, ca.SX) \
                else ca.DM(payload_inertia_kgm2)
            pl = _point(payload_mass_kg, c)
            d = d + pl + ca.vertcat(ic[0, 0], ic[0, 1], ic[0, 2], ic[1, 1], ic[1, 2], ic[2, 2],
                                    0, 0, 0, 0)
        parts.append(d)
    return ca.vertcat(*parts)
