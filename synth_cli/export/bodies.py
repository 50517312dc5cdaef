"""The bodies of an exported robot as cylinders in its link frames: tubes and drive housings.

The same placement as the inertia model (`selection.space`, `selection.geometry`): the tube of
link i runs straight from O_i to O_{i+1} (to the end-effector origin for the last link); the
motor and the transmission (gear or linear drive) of joint j are solid cylinders coaxial with
z_j, centred at O_j, on link j-1 (joint 1's on the base). Sizes come from the stored result
(`design/tubes`, `design/drives`). `to_urdf` writes each body as a `<visual>` and a
`<collision>` cylinder; a later bodies model (for collision checks) can replace this module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..results.record import StructureResult
from ..results.robot import chain_of
from ..selection.geometry import link_geometry

COLOURS = {"tube": (0.75, 0.76, 0.78, 1.0), "motor": (0.15, 0.25, 0.55, 1.0),
           "transmission": (0.85, 0.45, 0.1, 1.0)}


@dataclass(frozen=True)
class Cylinder:
    """A cylinder on `link` (0 = base, i = link i): centre and axis in that link's frame."""

    link: int
    kind: str             # "tube", "motor" or "transmission"
    centre: np.ndarray
    axis: np.ndarray      # unit vector
    radius_m: float
    length_m: float

    def transform(self) -> np.ndarray:
        """4 x 4 pose of the cylinder's own frame (z along the axis, at the centre)."""
        z = self.axis / np.linalg.norm(self.axis)
        helper = np.eye(3)[int(np.argmin(np.abs(z)))]
        x = np.cross(helper, z)
        x /= np.linalg.norm(x)
        t = np.eye(4)
        t[:3, :3] = np.column_stack([x, np.cross(z, x), z])
        t[:3, 3] = self.centre
        return t


def robot_cylinders(result: StructureResult) -> list[Cylinder]:
    """The tubes and drive housings of a stored design (empty where no parts are stored)."""
    if not result.tubes and not result.drives:
        return []
    chain, rho = chain_of(result)
    geo = link_geometry(chain, rho)
    out = []
    t = result.tubes
    for i in range(chain.n):
        if t and np.isfinite(t["outer_diameter_m"][i]):
            end = geo.tube_end[i]
            out.append(Cylinder(i + 1, "tube", end / 2, end / np.linalg.norm(end),
                                float(t["outer_diameter_m"][i]) / 2, float(t["length_m"][i])))
    d = result.drives
    for j in range(chain.n if d else 0):
        # the drive of joint j+1 (1-based) on link j; the base (frame 0) holds joint 1's
        for kind in ("motor", "transmission"):
            out.append(Cylinder(j, kind, np.asarray(geo.joint_pos[j], dtype=float),
                                np.asarray(geo.joint_axis[j], dtype=float),
                                float(d[f"{kind}_diameter_m"][j]) / 2,
                                float(d[f"{kind}_length_m"][j])))
    return out

