"""Per-sample kinematics the accuracy model needs: world frames, the tool point and the
translational Jacobian of the tool point (the end-effector origin) along a trajectory."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..regressors.stack import canonical
from ..symbolic import build_model, compiled


@lru_cache(maxsize=16)
def _functions(chain0):
    model = build_model(chain0)
    return compiled(model.fk, optimize=False), compiled(model.jacobian, optimize=False), model


@dataclass(frozen=True, eq=False)
class TrajectoryKinematics:
    """frames (N, n+1, 4, 4): world frames 0..n; ee (N, 4, 4); jv (N, 3, n): d p_tool / d q."""

    frames: np.ndarray
    ee: np.ndarray
    jv: np.ndarray

    @property
    def tool(self) -> np.ndarray:
        return self.ee[:, :3, 3]


def trajectory_kinematics(chain, rho, q) -> TrajectoryKinematics:
    chain0, shift = canonical(chain)
    fk, jac, _ = _functions(chain0)
    q0 = np.atleast_2d(np.asarray(q, dtype=float)) + shift
    rho = np.asarray(rho, dtype=float).reshape(-1)
    t_frames, t_ee = fk(q0, rho)
    t_ee = t_ee.reshape(-1, 4, 4)
    n_t, n = q0.shape
    frames = t_frames.reshape(n_t, 4, n + 1, 4).transpose(0, 2, 1, 3)
    j = jac(q0, rho).reshape(n_t, 6, n)
    return TrajectoryKinematics(np.ascontiguousarray(frames), t_ee, np.ascontiguousarray(j[:, :3]))


def inertia_regressor(chain, rho, q) -> np.ndarray:
    """(N, n, 10 n): row j at sample t is d M_jj / d delta, the diagonal of the joint-space
    inertia matrix (the inertia each joint sees with the others held), linear in delta."""
    chain0, shift = canonical(chain)
    f = _regressor(chain0)
    q0 = np.atleast_2d(np.asarray(q, dtype=float)) + shift
    n_t, n = q0.shape
    rho = np.asarray(rho, dtype=float).reshape(-1)
    out = np.empty((n_t, n, 10 * n))
    zeros = np.zeros((n_t, n))
    for j in range(n):
        e = np.zeros((n_t, n))
        e[:, j] = 1.0
        out[:, j] = f(q0, zeros, e, rho, np.zeros(3)).reshape(n_t, n, 10 * n)[:, j]
    return out


@lru_cache(maxsize=16)
def _regressor(chain0):
    return compiled(_functions(chain0)[2].regressor, optimize=False)
