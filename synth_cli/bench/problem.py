"""What every method is given: one robot, one joint trajectory, one sequence of deltas.

`Kernels` holds what is built once per robot (the CasADi model, the base parameters and the
compiled evaluators); `Problem` adds a trajectory of N samples. The regressor stack comes in two
layouts: `DENSE`, the (N n x dim beta) stack of the base regressor, and `JOINT_NONZERO`, per
joint i the (N x nz_i) block of its structurally non-zero base-regressor columns (the zeros of
Table 1, row E, are never stored or multiplied; the paper's row H counts the same products).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from ..chain import JointType
from ..robots import reference_chain, reference_delta
from ..symbolic import (barycentric_to_delta, build_model, compiled, delta_to_barycentric,
                        identify_base_parameters)
from ..symbolic.baseparams import base_invdyn_function, base_regressor_function

GRAVITY_MPS2 = (0.0, 0.0, -9.81)


class StackLayout(enum.Enum):
    DENSE = "dense"
    JOINT_NONZERO = "nonzero"


class Kernels:
    """Model, base parameters and compiled evaluators of one reference robot."""

    def __init__(self, robot: str, threads: int = 1):
        self.robot = robot
        self.chain = reference_chain(robot)
        self.model = build_model(self.chain)
        self.base = identify_base_parameters(self.model)
        self.rho = np.asarray(self.chain.rho_vector(), dtype=float)
        self.delta0 = reference_delta(robot)
        self.threads = threads
        self.n = self.chain.n

    @cached_property
    def invdyn(self):
        """(q, qd, qdd, rho, g, delta) -> tau, compiled, whole trajectory per call."""
        return compiled(self.model.invdyn, threads=self.threads)

    @cached_property
    def invdyn_beta(self):
        """(q, qd, qdd, rho, g, beta) -> tau: Newton-Euler in the base parameters."""
        return compiled(base_invdyn_function(self.model, self.base), threads=self.threads)

    @cached_property
    def regressor_dense(self):
        """(q, qd, qdd, rho, g) -> Phi_beta, outputs (N, n, dim beta)."""
        return compiled(base_regressor_function(self.model, self.base), threads=self.threads)

    @cached_property
    def nonzero_columns(self) -> tuple[np.ndarray, ...]:
        """Per joint, the base-regressor columns that are not zero at every sample."""
        phi = self.model.regressor_expr[:, list(self.base.independent)]
        cols = []
        for i in range(self.n):
            keep = [j for j in range(self.base.n_beta)
                    if not self.base.zero_mask[i, j] and not phi[i, j].is_zero()]
            cols.append(np.array(keep, dtype=int))
        return tuple(cols)

    @cached_property
    def regressor_nonzero(self):
        """(q, qd, qdd, rho, g) -> n outputs, output i (N, 1, nz_i): row i of Phi_beta on its
        non-zero columns."""
        s = self.model.sym
        phi = self.model.regressor_expr[:, list(self.base.independent)]
        outs = [phi[i, [int(j) for j in cols]] for i, cols in enumerate(self.nonzero_columns)]
        f = ca.Function(f"{self.robot}_base_regressor_nz", [s.q, s.qd, s.qdd, s.rho, s.g], outs,
                        ["q", "qd", "qdd", "rho", "g"], [f"phi_{i + 1}" for i in range(self.n)])
        return compiled(f, threads=self.threads)


def trajectory(chain, n_samples: int, rng: np.random.Generator, duration_s: float = 2.0):
    """A smooth joint trajectory: three sines per joint; returns (q, qd, qdd), each (N, n)."""
    n = chain.n
    t = np.linspace(0.0, duration_s, n_samples)[:, None]
    q, qd, qdd = np.zeros((n_samples, n)), np.zeros((n_samples, n)), np.zeros((n_samples, n))
    for i, joint in enumerate(chain.joints):
        scale = 0.05 if joint.type is JointType.P else 1.0
        for _ in range(3):
            amp = scale * rng.uniform(0.1, 0.5)
            omega = 2 * np.pi * rng.uniform(0.2, 1.5)
            phase = rng.uniform(0, 2 * np.pi)
            arg = omega * t[:, 0] + phase
            q[:, i] += amp * np.sin(arg)
            qd[:, i] += amp * omega * np.cos(arg)
            qdd[:, i] -= amp * omega**2 * np.sin(arg)
    return q, qd, qdd


def random_deltas(delta0, k: int, rng: np.random.Generator) -> np.ndarray:
    """k physically consistent variations of delta0 (masses, centres of mass and central
    inertias of every link changed), as a (k, 10 n) array."""
    n = delta0.size // 10
    links = [delta_to_barycentric(delta0[10 * i:10 * i + 10]) for i in range(n)]
    out = np.empty((k, delta0.size))
    for row in range(k):
        parts = []
        for mass, com, inertia in links:
            parts.append(barycentric_to_delta(mass * rng.uniform(0.5, 1.5),
                                              com + rng.uniform(-0.02, 0.02, 3),
                                              inertia * rng.uniform(0.5, 1.5)))
        out[row] = np.concatenate(parts)
    return out


@dataclass(frozen=True)
class Problem:
    """One robot, one trajectory of N samples, gravity in the world frame."""

    kernels: Kernels
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    gravity_mps2: np.ndarray

    @property
    def n_samples(self) -> int:
        return self.q.shape[0]

    @property
    def n(self) -> int:
        return self.kernels.n


def make_problem(kernels: Kernels, n_samples: int, rng: np.random.Generator) -> Problem:
    q, qd, qdd = trajectory(kernels.chain, n_samples, rng)
    return Problem(kernels, q, qd, qdd, np.array(GRAVITY_MPS2))
