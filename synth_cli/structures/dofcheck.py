"""Task-DoF check that trusts no rule: the end-effector twist at random states.

At random joint states and random generic parameters (lengths 0.2..1 m with random sign, free
angles generic), every twist component outside the task's mask must vanish and the masked rows
of the geometric Jacobian must have full rank (= number of joints). A chain whose translational
rows and rotational rows each have full rank but not jointly is *rank-deficient* (for example
four parallel revolute axes in a 3T3R chain).
"""

from __future__ import annotations

import enum

import numpy as np

from ..dof import TaskDoF
from .kinematics import Spec, batch_fk, batch_jacobian, random_state, sample_angles

N_SAMPLES = 4
ZERO_TOL = 1e-9
RANK_TOL = 1e-7


class DofStatus(enum.Enum):
    OK = "ok"
    RANK_DEFICIENT = "rank-deficient"
    FAILED = "failed"


def _rank(m: np.ndarray) -> np.ndarray:
    if m.shape[-2] == 0:
        return np.zeros(m.shape[:-2], int)
    s = np.linalg.svd(m, compute_uv=False)
    return np.sum(s > RANK_TOL * np.maximum(s[..., :1], 1.0), -1)


def check_templates(templates: list[tuple[Spec, ...]], dof: TaskDoF,
                    rng: np.random.Generator) -> list[DofStatus]:
    """DoF status of each template of one joint sequence."""
    types = "".join(s.type for s in templates[0])
    ang = sample_angles(templates, rng, N_SAMPLES)
    a, d, q = random_state(types, ang["beta"].shape[:-1], rng)
    rots, poss = batch_fk(types, ang["beta"], ang["alpha"], ang["theta"], a, d, q)
    jac = batch_jacobian(types, rots, poss)                     # (S, M, 6, n)
    return [DofStatus(s) for s in classify(jac, dof)]


def classify(jac: np.ndarray, dof: TaskDoF) -> list[str]:
    """Status per template from Jacobians (S, M, 6, n); the worst sample decides."""
    mask = np.array([c == "1" for c in dof.mask])
    off = np.max(np.abs(jac[..., ~mask, :]), axis=(-1, -2), initial=0.0)   # (S, M)
    n = jac.shape[-1]
    full = _rank(jac[..., mask, :]) == n
    trans = mask.copy()
    trans[3:] = False
    rot = mask.copy()
    rot[:3] = False
    separate = ((_rank(jac[..., trans, :]) == dof.n_translations)
                & (_rank(jac[..., rot, :]) == dof.n_rotations))
    zero = np.all(off < ZERO_TOL, axis=0)
    out = []
    for m in range(jac.shape[1]):
        if zero[m] and np.all(full[:, m]):
            out.append("ok")
        elif zero[m] and np.all(separate[:, m]):
            out.append("rank-deficient")
        else:
            out.append("failed")
    return out


def check_jacobians(jacobians: list[np.ndarray], dof: TaskDoF) -> str:
    """Status from a list of 6 x n Jacobians of one chain (e.g. from the CasADi model)."""
    jac = np.stack(jacobians)[:, None]
    return classify(jac, dof)[0]
