"""The regressor stacks of one kinematic design over a whole trajectory.

For a candidate (chain, rho, q(t), gravity) the base-parameter regressor stack Phi_beta (N x n x
dim beta) with K (beta = K delta) and the internal-wrench regressor stack Phi_w (N x 6n x 10n)
are computed in one compiled evaluation each. While loop 3 runs they are constant: every
drive-train or link-geometry candidate then costs a matrix product,

    tau(t) = Phi_beta(t) K delta,        w(t) = Phi_w(t) delta.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, replace
from functools import lru_cache

import casadi as ca
import numpy as np

from .. import __version__
from ..chain import Chain
from ..errors import ConfigError
from ..symbolic import BaseParameters, build_model, compiled, identify_base_parameters
from ..symbolic.baseparams import base_regressor_function

FORMAT = "synth-regressor-stack-1"  # of the key (the stacks); cache.py: entry layouts
IDENTIFY = {"n_samples": 40, "seed": 0}  # settings of identify_base_parameters (part of the key)


@dataclass(frozen=True, eq=False)
class RegressorStack:
    """Everything loop 3 needs from the kinematics, fixed while drives and tubes change.

    phi_beta: (N, n, n_beta), tau = phi_beta @ (K delta) at each sample;
    phi_wrench: (N, 6 n, 10 n) or None, joint wrenches (f_i, m_i of link i-1 on link i, in frame
    i, about O_i) = phi_wrench @ delta.
    """

    chain: Chain
    rho: np.ndarray
    gravity: np.ndarray
    t: np.ndarray | None
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    base: BaseParameters
    phi_beta: np.ndarray
    phi_wrench: np.ndarray | None
    key: str
    from_cache: bool = field(default=False)

    @property
    def n(self) -> int:
        return self.chain.n

    @property
    def n_samples(self) -> int:
        return self.q.shape[0]

    @property
    def K(self) -> np.ndarray:
        return self.base.K

    def torques(self, delta) -> np.ndarray:
        """Joint torques/forces (N, n) for delta (10 n,), or (N, n, k) for delta (10 n, k)."""
        beta = self.base.K @ np.asarray(delta, dtype=float)
        return self.phi_beta @ beta

    def wrenches(self, delta) -> np.ndarray:
        """Joint wrenches (N, 6 n) for delta (10 n,)."""
        if self.phi_wrench is None:
            raise ValueError("this stack was built without the wrench regressor")
        return self.phi_wrench @ np.asarray(delta, dtype=float)


def _arrays(chain: Chain, rho, q, qd, qdd, gravity, t):
    n = chain.n
    rho = np.ascontiguousarray(rho, dtype=np.float64).reshape(-1)
    if rho.size != chain.n_rho:
        raise ConfigError(f"chain {chain.name}: rho has {rho.size} entries, the chain has "
                          f"{chain.n_rho} parameters ({', '.join(chain.params)})")
    g = np.ascontiguousarray(gravity, dtype=np.float64).reshape(-1)
    if g.size != 3:
        raise ConfigError(f"gravity must be a 3-vector, got {g.size} entries")
    traj = []
    for name, a in (("q", q), ("qd", qd), ("qdd", qdd)):
        a = np.ascontiguousarray(a, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != n:
            raise ConfigError(f"chain {chain.name}: {name} must have shape (N, {n}), "
                              f"got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ConfigError(f"chain {chain.name}: {name} has non-finite entries")
        traj.append(a)
    if not traj[0].shape == traj[1].shape == traj[2].shape:
        raise ConfigError(f"chain {chain.name}: q, qd and qdd have different numbers of samples")
    if t is not None:
        t = np.ascontiguousarray(t, dtype=np.float64).reshape(-1)
        if t.size != traj[0].shape[0]:
            raise ConfigError(f"t has {t.size} samples, q has {traj[0].shape[0]}")
    return rho, g, t, traj


def stack_key(chain: Chain, rho, q, qd, qdd, gravity, t=None, wrenches: bool = True) -> str:
    """Hash of everything that determines the stacks (structure, rho, base placement,
    trajectory samples, gravity, synth and casadi versions)."""
    rho, g, t, traj = _arrays(chain, rho, q, qd, qdd, gravity, t)
    h = hashlib.sha256()
    for part in (FORMAT, __version__, ca.__version__, repr(chain), repr(IDENTIFY),
                 f"wrenches={bool(wrenches)}"):
        h.update(part.encode())
        h.update(b"\0")
    for a in (rho, g, *traj):
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    h.update(b"t:none" if t is None else t.tobytes())
    return h.hexdigest()


@lru_cache(maxsize=16)
def _model(chain: Chain):
    return build_model(chain)


@lru_cache(maxsize=16)
def _base_function(chain: Chain, independent: tuple[int, ...]):
    model = _model(chain)
    base = BaseParameters(independent, (), (), np.zeros((0, 0)), np.zeros((0, 0)))
    return compiled(base_regressor_function(model, base), optimize=False)


@lru_cache(maxsize=16)
def _wrench_function(chain: Chain):
    return compiled(_model(chain).wrench_regressor, optimize=False)


def canonical(chain: Chain) -> tuple[Chain, np.ndarray]:
    """(chain with numeric joint offsets moved out and no nominal values, the offsets).

    The regressors of `chain` at q equal those of the canonical chain at q + offsets, so all
    candidates of a structure (loop 2 shifts the offsets per candidate) share one model and
    one compiled function (in this process and, through the code cache, across processes)."""
    shift = np.array([j.offset if isinstance(j.offset, float) else 0.0 for j in chain.joints])
    joints = tuple(replace(j, offset=0.0) if isinstance(j.offset, float) else j
                   for j in chain.joints)
    return Chain(chain.name, joints, base=chain.base, ee=chain.ee), shift


def canonical_model(chain: Chain):
    """(the ChainModel of `canonical(chain)`, the offsets), built once for all candidates of a
    structure: its functions at q + offsets (numpy's addition, the one the chain's own
    expressions do first) give the chain's values bit for bit, without a model of its own
    (an fk Function and its mapped buffers: about 5 ms per candidate)."""
    chain0, shift = canonical(chain)
    return _model(chain0), shift


def compute_stack(chain: Chain, rho, q, qd, qdd, gravity, t=None,
                  wrenches: bool = True) -> RegressorStack:
    """Compute the stacks without any cache (one compiled evaluation per regressor)."""
    rho, g, t, (q, qd, qdd) = _arrays(chain, rho, q, qd, qdd, gravity, t)
    chain0, shift = canonical(chain)
    model = _model(chain0)
    base = identify_base_parameters(model, rho, gravity=g, **IDENTIFY)
    q0 = q + shift
    phi_beta = _base_function(chain0, base.independent)(q0, qd, qdd, rho, g)
    phi_beta = phi_beta.reshape(q.shape[0], chain.n, base.n_beta)   # (N, n) when n_beta = 1
    phi_w = _wrench_function(chain0)(q0, qd, qdd, rho, g) if wrenches else None
    return RegressorStack(chain, rho, g, t, q, qd, qdd, base, phi_beta, phi_w,
                          stack_key(chain, rho, q, qd, qdd, g, t, wrenches))
