"""The tool height of a 2T1R structure: one linear equality on the link parameters.

For a 2T1R structure every revolute axis is parallel to the world z axis and every prismatic
joint moves in the x-y plane, so the tool point's z does not depend on q and is an affine
function a . rho + b of the link parameters (base z, the d's along the parallel axes). The 2T1R
NLP constrains x, y and the heading at the keypoints; this row puts the tool point on the task
plane (z of the trajectory) as well. Self-collision avoidance may stack the links at
different heights: the row keeps the tool on the plane while it does.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

AFFINE_TOLERANCE = 1e-9  # m: z against a . rho + b, and dz/dq, at the sampled configurations
SAMPLES = 8


@dataclass(frozen=True, eq=False)
class ToolPlane:
    """z_tool(rho) = a . rho + b; the task plane is z = height."""
    a: np.ndarray  # (n_rho,)
    b: float
    height: float

    @property
    def rhs(self) -> float:
        """a . rho = rhs puts the tool point on the plane."""
        return self.height - self.b

    def violation(self, rho: np.ndarray) -> np.ndarray:
        """|z_tool - height| (m) for rho (n_rho,) or (P, n_rho)."""
        return np.abs(np.asarray(rho) @ self.a - self.rhs)

    def project(self, rho: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """The nearest points to rho (P, n_rho) inside [lo, hi] with a . rho = rhs (x(l) =
        clip(rho + l a) with a . x(l) = rhs, l by bisection, then the rest along the free
        coordinates); where the plane is out of reach inside the bounds, the nearest end."""
        rho = np.atleast_2d(np.asarray(rho, dtype=float))
        a, c = self.a, self.rhs
        nz = np.abs(a) > 0
        span = float(np.max((hi - lo)[nz] / np.abs(a[nz]))) + 1.0
        lam_lo = np.full(rho.shape[0], -span)
        lam_hi = np.full(rho.shape[0], span)
        at = lambda lam: np.clip(rho + lam[:, None] * a, lo, hi)  # noqa: E731
        for _ in range(80):
            mid = (lam_lo + lam_hi) / 2
            below = at(mid) @ a < c
            lam_lo, lam_hi = np.where(below, mid, lam_lo), np.where(below, lam_hi, mid)
        x = at((lam_lo + lam_hi) / 2)
        free = nz & (x > lo) & (x < hi)
        w = np.where(free, a, 0.0)
        norm = (w**2).sum(axis=1)
        step = np.where(norm > 0, (c - x @ a) / np.where(norm > 0, norm, 1.0), 0.0)
        return np.clip(x + step[:, None] * w, lo, hi)


def tool_plane(kin: ca.Function, sym_q, sym_rho, lo: np.ndarray, hi: np.ndarray,
               height: float, q_lo: np.ndarray, q_hi: np.ndarray) -> ToolPlane | None:
    """The affine tool height of a 2T1R chain (`kin`: (q, rho) -> p, ...), verified at
    SAMPLES random configurations (z independent of q, its gradient in rho constant); None
    when the height does not depend on rho (nothing to constrain) or is not affine."""
    z = kin(sym_q, sym_rho)[0][2]
    grads = ca.Function("tool_z", [sym_q, sym_rho],
                        [z, ca.jacobian(z, sym_q), ca.jacobian(z, sym_rho)])
    rng = np.random.default_rng(0)
    a, b = None, None
    for _ in range(SAMPLES):
        rho = lo + (hi - lo) * rng.random(lo.size)
        q = q_lo + (q_hi - q_lo) * rng.random(q_lo.size)
        zv, dq, dr = (np.asarray(v, dtype=float).ravel() for v in grads(q, rho))
        if a is None:
            a = dr
            b = float(zv[0] - a @ rho)
        if (np.abs(dq).max(initial=0.0) > AFFINE_TOLERANCE
                or np.abs(dr - a).max(initial=0.0) > AFFINE_TOLERANCE
                or abs(float(zv[0]) - (a @ rho + b)) > AFFINE_TOLERANCE):
            return None
    a = np.where(np.abs(a) > AFFINE_TOLERANCE, a, 0.0)
    if not a.any():
        return None
    return ToolPlane(a, b, float(height))
