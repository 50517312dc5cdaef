"""Batch numpy kinematics of MDH templates, for screening thousands of candidates at once.

A template is written per joint as `Spec(type, beta, alpha, theta)`: the angles are numbers or
FREE (a free kinematic parameter). Lengths follow one pattern for every structure: `a_i` is free
for i >= 2 (`a_1 = 0`, `b_i = 0`), `d_i` is free for a revolute joint; the joint variable is
theta (R) or d (P). This module evaluates many templates of one joint sequence together: axis
directions (for the relation signature) and the geometric Jacobian (for the task-DoF check). The
CasADi model (`synth_cli.symbolic.build_model`) is the reference it is tested against.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FREE = None  # marker of a free angle in a Spec


@dataclass(frozen=True)
class Spec:
    """One joint of a template: type 'R'/'P' and the angles beta, alpha, theta (FREE or rad)."""

    type: str
    beta: float | None = 0.0
    alpha: float | None = 0.0
    theta: float | None = 0.0


def _rz(t: np.ndarray) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    z, o = np.zeros_like(t), np.ones_like(t)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1),
                     np.stack([z, z, o], -1)], -2)


def _rx(t: np.ndarray) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    z, o = np.zeros_like(t), np.ones_like(t)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1),
                     np.stack([z, s, c], -1)], -2)


def _exact(x: np.ndarray) -> np.ndarray:
    """Snap numeric multiples of pi/2 so that structural zeros stay exactly zero."""
    k = np.round(x / (np.pi / 2))
    return np.where(np.abs(x - k * np.pi / 2) < 1e-12, k * np.pi / 2, x)


def sample_angles(templates: list[tuple[Spec, ...]], rng: np.random.Generator,
                  n_samples: int) -> dict[str, np.ndarray]:
    """Numeric beta/alpha/theta (S, M, n) with free angles and R joint angles drawn generic."""
    m, n = len(templates), len(templates[0])
    out = {}
    for key in ("beta", "alpha", "theta"):
        fixed = np.array([[np.nan if getattr(s, key) is FREE else getattr(s, key) for s in t]
                          for t in templates], dtype=float).reshape(m, n)
        # generic free angles: away from multiples of pi/2
        rnd = (rng.uniform(0.25, 1.3, size=(n_samples, m, n))
               * rng.choice([-1, 1], (n_samples, m, n)))
        out[key] = np.where(np.isnan(fixed), rnd, _exact(fixed))
    return out


def batch_fk(types: str, beta, alpha, theta, a, d, q) -> tuple[np.ndarray, np.ndarray]:
    """World rotations (..., n, 3, 3) and origins (..., n, 3) of frames 1..n.

    All inputs (..., n); `q` adds to theta (R) or d (P)."""
    is_r = np.array([t == "R" for t in types])
    th = theta + np.where(is_r, q, 0.0)
    dd = d + np.where(is_r, 0.0, q)
    local = _rz(beta) @ _rx(alpha) @ _rz(th)
    shape = beta.shape[:-1]
    rot = np.broadcast_to(np.eye(3), shape + (3, 3)).copy()
    pos = np.zeros(shape + (3,))
    rots, poss = [], []
    ex = np.array([1.0, 0.0, 0.0])
    for i in range(len(types)):
        r_beta = rot @ _rz(beta[..., i])
        pos = pos + (r_beta @ ex) * a[..., i, None]
        rot = rot @ local[..., i, :, :]
        pos = pos + rot[..., :, 2] * dd[..., i, None]
        rots.append(rot)
        poss.append(pos)
    return np.stack(rots, -3), np.stack(poss, -2)


def batch_jacobian(types: str, rots: np.ndarray, poss: np.ndarray) -> np.ndarray:
    """Geometric Jacobian (..., 6, n), rows vx vy vz wx wy wz, at the origin of frame n."""
    z = rots[..., :, :, 2]                       # (..., n, 3)
    p_e = poss[..., -1, :][..., None, :]
    is_r = np.array([t == "R" for t in types])[:, None]
    v = np.where(is_r, np.cross(z, p_e - poss), z)
    w = np.where(is_r, z, 0.0)
    return np.swapaxes(np.concatenate([v, w], -1), -1, -2)


def random_state(types: str, shape: tuple[int, ...], rng: np.random.Generator):
    """Generic lengths (a_1 = 0, d only for R) and joint values for `batch_fk`."""
    n = len(types)
    a = rng.uniform(0.2, 1.0, shape + (n,)) * rng.choice([-1, 1], shape + (n,))
    a[..., 0] = 0.0
    is_r = np.array([t == "R" for t in types])
    d = np.where(is_r, rng.uniform(0.2, 1.0, shape + (n,)), 0.0)
    q = rng.uniform(-np.pi, np.pi, shape + (n,))
    return a, d, q
