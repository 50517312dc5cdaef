"""Base inertial parameters beta = K(rho) delta, found numerically (Khalil's column choice).

The torque regressor is stacked over random samples of (q, qd, qdd, g); its columns are visited
link by link from the base outwards and, within a link, in the priority XX, XY, XZ, YZ, ZZ, MX,
MY, YY, MZ, M; a column joins the independent set when it is not a linear combination of those
already chosen. The remaining columns are expressed exactly in the chosen ones, which gives K.
Plain QR with column pivoting would pick another basis with other zeros.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import SolveError
from .inertia import PARAM_NAMES, delta_names

PRIORITY = ("XX", "XY", "XZ", "YZ", "ZZ", "MX", "MY", "YY", "MZ", "M")
_RANK_TOL = 1e-8
_ZERO_TOL = 1e-10


@dataclass(frozen=True)
class BaseParameters:
    """independent: delta indices forming beta, in beta order; K: dim beta x 10 n at `rho`;
    zero_mask: n x dim beta, True where the base regressor is zero at every sample."""

    independent: tuple[int, ...]
    names: tuple[str, ...]
    rho: tuple[float, ...]
    K: np.ndarray
    zero_mask: np.ndarray

    @property
    def n_beta(self) -> int:
        return len(self.independent)

    @property
    def zeros(self) -> tuple[int, int]:
        return int(self.zero_mask.sum()), int(self.zero_mask.size)

    def beta(self, delta) -> np.ndarray:
        """beta = K delta; delta may be (10 n,) or (10 n, k) for k designs at once."""
        return self.K @ np.asarray(delta, dtype=float)


def _priority_order(n: int) -> list[int]:
    return [10 * i + PARAM_NAMES.index(p) for i in range(n) for p in PRIORITY]


def _random_samples(model, n_samples: int, gravity, rng):
    n = model.n
    q = rng.uniform(-np.pi, np.pi, (n_samples, n))
    qd = rng.uniform(-2, 2, (n_samples, n))
    qdd = rng.uniform(-5, 5, (n_samples, n))
    if gravity is None:
        g = rng.normal(size=(n_samples, 3))
        g *= 9.81 / np.linalg.norm(g, axis=1, keepdims=True)
    else:
        g = np.tile(np.asarray(gravity, dtype=float).reshape(1, 3), (n_samples, 1))
    return q, qd, qdd, g


def stacked_regressor(model, rho, q, qd, qdd, g) -> np.ndarray:
    """(S, n, 10 n) regressor at S samples, through CasADi's VM (for small S only)."""
    s = q.shape[0]
    f = model.regressor.map(s)
    out = f(q.T, qd.T, qdd.T, np.tile(np.reshape(rho, (-1, 1)), (1, s)), g.T)
    n = model.n
    return np.asarray(out.full()).reshape(n, s, 10 * n).transpose(1, 0, 2)


def identify_base_parameters(model, rho=None, *, gravity=None, n_samples: int = 40,
                             seed: int = 0) -> BaseParameters:
    """Base parameters of `model` at kinematic parameters `rho` (default: the chain's nominal).

    gravity=None draws a general gravity direction per sample (the generic case); pass a
    3-vector to identify for one fixed gravity vector in the world frame.
    """
    n = model.n
    rho = np.asarray(model.chain.rho_vector() if rho is None else rho, dtype=float)
    rng = np.random.default_rng(seed)
    phi = stacked_regressor(model, rho, *_random_samples(model, n_samples, gravity, rng))
    a = phi.reshape(-1, 10 * n)
    scale = np.linalg.norm(a, axis=0)
    basis = np.zeros((a.shape[0], 0))
    chosen = []
    for col in _priority_order(n):
        if scale[col] <= _ZERO_TOL * max(1.0, scale.max()):
            continue
        v = a[:, col] / scale[col]
        for _ in range(2):  # Gram-Schmidt, re-orthogonalized
            v = v - basis @ (basis.T @ v)
        r = np.linalg.norm(v)
        if r > _RANK_TOL:
            basis = np.column_stack([basis, v / r])
            chosen.append(col)
    ind = np.array(chosen, dtype=int)
    x, *_ = np.linalg.lstsq(a[:, ind], a, rcond=None)
    x[np.abs(x) < 1e-12 * max(1.0, np.abs(x).max())] = 0.0
    x[:, ind] = np.eye(len(ind))
    residual = np.abs(a[:, ind] @ x - a).max()
    if residual > 1e-9 * max(1.0, np.abs(a).max()):
        raise SolveError(f"chain {model.chain.name}: base-parameter grouping is not exact "
                         f"(residual {residual:.2e})")
    block = phi[:, :, ind]
    zero_mask = np.all(np.abs(block) <= _ZERO_TOL * max(1.0, np.abs(phi).max()), axis=0)
    names = delta_names(n)
    return BaseParameters(independent=tuple(int(i) for i in ind),
                          names=tuple(names[i] for i in ind), rho=tuple(rho.tolist()),
                          K=x, zero_mask=zero_mask)


def base_regressor_function(model, base: BaseParameters) -> ca.Function:
    """(q, qd, qdd, rho, g) -> Phi_beta (n x dim beta), the columns of Phi in beta."""
    s = model.sym
    phi = model.regressor_expr[:, list(base.independent)]
    return ca.Function(f"{model.chain.name}_base_regressor", [s.q, s.qd, s.qdd, s.rho, s.g],
                       [phi], ["q", "qd", "qdd", "rho", "g"], ["Phi_beta"])


def base_invdyn_function(model, base: BaseParameters) -> ca.Function:
    """(q, qd, qdd, rho, g, beta) -> tau: Newton-Euler with beta in place of its columns of delta
    and zeros elsewhere; equal to Phi_beta beta."""
    s = model.sym
    beta = ca.SX.sym("beta", base.n_beta)
    sub = ca.SX.zeros(10 * model.n)
    for k, i in enumerate(base.independent):
        sub[i] = beta[k]
    tau = ca.substitute(model.tau_expr, s.delta, sub)
    return ca.Function(f"{model.chain.name}_base_invdyn", [s.q, s.qd, s.qdd, s.rho, s.g, beta],
                       [tau], ["q", "qd", "qdd", "rho", "g", "beta"], ["tau"])
