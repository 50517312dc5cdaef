"""Vectorized evaluation of a whole population of drive-train and link-geometry designs.

With the kinematics fixed, joint torques are affine in the design quantities c (see `space`):
tau(t) = Phi_beta(t) K (delta_0 + A c). The product Phi_beta K [A, delta_0] is formed once, its
rows joint by joint and pre-multiplied by sign(qd), so that for all samples and all designs the
torques are one matrix-matrix product; a positive entry then means the drive delivers power
(motoring), a negative one that it absorbs power (generating). Samples where qd = 0 are moved to
the end of each joint's block and always use the motoring factor.

Per joint: gear output torque tau; with the reflected inertia r^2 J qdd added, the motor torque
is tau_tot / (r eta) when motoring and tau_tot eta / r when generating; motor speed r |qd|.
Sums of squares of tau and tau_tot over all samples are exact quadratic forms in c, so only the
motoring part needs a pass over the samples. Stresses come from the joint wrenches, also affine
in c, rotated into each tube's frame once.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..chain import JointType
from ..errors import ConfigError
from .settings import Objective, SelectionSettings
from .space import DesignSpace


@dataclass(frozen=True, eq=False)
class Evaluation:
    """mass_kg, energy_j (or None), G: normalized constraints value/limit - 1 (<= 0 feasible),
    cv: summed positive parts of G."""

    mass_kg: np.ndarray
    energy_j: np.ndarray | None
    G: np.ndarray
    names: tuple[str, ...]

    @property
    def cv(self) -> np.ndarray:
        return np.maximum(self.G, 0).sum(axis=1)

    @property
    def feasible(self) -> np.ndarray:
        return np.all(self.G <= 0, axis=1)

    def objectives(self, objectives) -> np.ndarray:
        cols = [self.mass_kg if o is Objective.MASS else self.energy_j for o in objectives]
        return np.stack(cols, axis=1)


def constraint_names(space: DesignSpace, stress: bool) -> tuple[str, ...]:
    names = []
    for j, t in enumerate(space.types):
        k = j + 1
        trans = ["gear_speed", "gear_repeated_peak", "gear_rated"] if t is JointType.R else \
            ["drive_speed", "drive_peak_force", "drive_rated_force"]
        names += [f"motor_peak{k}", f"motor_rms{k}", f"motor_speed{k}"] + [f"{x}{k}" for x in trans]
    if stress:
        names += [f"stress{i + 1}" for i in space.tube_links]
    return tuple(names)


def _time_weights(t, n_samples):
    if t is None:
        return None
    t = np.asarray(t, dtype=float)
    if n_samples < 2:
        return np.zeros(n_samples)
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ConfigError("trajectory time samples must increase")
    w = np.zeros(n_samples)
    w[:-1] += dt / 2
    w[1:] += dt / 2
    return w


class PopulationEvaluator:
    """Precomputes the regressors in the design quantities for one stack and design space."""

    def __init__(self, stack, space: DesignSpace, settings: SelectionSettings):
        self.space, self.settings = space, settings
        self.stress = settings.stress and bool(space.tube_links)
        if self.stress and stack.phi_wrench is None:
            raise ConfigError("stress constraints need a regressor stack with wrenches")
        self.need_energy = Objective.ENERGY in settings.objectives
        dtype = np.dtype(settings.dtype)
        q, qd, qdd = stack.q, stack.qd, stack.qdd
        n_t, n = q.shape
        self.n_samples = n_t
        weights = _time_weights(stack.t, n_t)
        if self.need_energy and weights is None:
            raise ConfigError("the energy objective needs the trajectory time samples t")
        aug = np.column_stack([space.A, space.delta0])          # 10 n x (n_c + 1)
        phi_c = stack.phi_beta @ (stack.K @ aug)                  # N x n x (n_c + 1)
        rest = qd == 0
        sign = np.where(qd < 0, -1.0, 1.0)
        self.moving = (~rest).sum(axis=0)
        m = np.empty((n, n_t, aug.shape[1]))
        self.qdd_s = np.empty((n, n_t))
        self.w_s = np.empty((n, n_t))
        for j in range(n):
            order = np.argsort(rest[:, j], kind="stable")
            m[j] = sign[order, j, None] * phi_c[order, j, :]
            self.qdd_s[j] = sign[order, j] * qdd[order, j]
            if weights is not None:
                self.w_s[j] = np.abs(qd[order, j]) * weights[order]
        self.gram = np.einsum("jti,jtk->jik", m, m)               # sums of squares of tau
        self.h = np.einsum("jti,jt->ji", m, self.qdd_s)
        self.q2 = np.einsum("jt,jt->j", self.qdd_s, self.qdd_s)
        self.m = np.ascontiguousarray(m, dtype=dtype)             # n x N x (n_c + 1)
        self.qdd_s = self.qdd_s.astype(dtype)
        self.w_s = self.w_s.astype(dtype)
        self.qd_max = np.abs(qd).max(axis=0)
        self.dtype = dtype
        self.wrench = []
        if self.stress:
            for i, rot in zip(space.tube_links, space.tube_rot):
                w = stack.phi_wrench[:, 6 * i:6 * i + 6, :] @ aug      # N x 6 x (n_c + 1)
                w = np.concatenate([np.einsum("ab,tbk->tak", rot, w[:, :3]),
                                    np.einsum("ab,tbk->tak", rot, w[:, 3:])], axis=1)
                self.wrench.append(np.ascontiguousarray(w.transpose(1, 0, 2), dtype=dtype))
        self.names = constraint_names(space, self.stress)

    def __call__(self, X) -> Evaluation:
        X = np.asarray(X, dtype=np.int64)
        if X.ndim != 2 or X.shape[1] != self.space.n_genes:
            raise ValueError(f"designs must be (P, {self.space.n_genes}) integer genes")
        step = self.settings.chunk
        blocks = [X[a:a + step] for a in range(0, X.shape[0], step)]
        if self.settings.threads > 1 and len(blocks) > 1:
            with ThreadPoolExecutor(self.settings.threads) as pool:
                parts = list(pool.map(self._block, blocks))
        else:
            parts = [self._block(b) for b in blocks]
        energy = np.concatenate([p[1] for p in parts]) if self.need_energy else None
        return Evaluation(np.concatenate([p[0] for p in parts]), energy,
                          np.concatenate([p[2] for p in parts]), self.names)

    def _block(self, X):
        sp, n_t = self.space, self.n_samples
        n, p = sp.n, X.shape[0]
        drives, tubes = sp.drive_properties(X), sp.tube_properties(X)
        c = np.vstack([sp.quantities(X, drives, tubes), np.ones((1, p))])
        cd = c.astype(self.dtype)
        g = np.empty((p, len(self.names)))
        energy = np.zeros(p)
        tj = np.empty((n_t, p), dtype=self.dtype)
        buf = np.empty((n_t, p), dtype=self.dtype)
        for j in range(n):
            np.matmul(self.m[j], cd, out=tj)                 # torques of joint j, all designs
            mv = self.moving[j]
            r, eta, jr = drives["ratio"][j], drives["eta"][j], drives["j_reflected"][j]
            out_peak = np.maximum(tj.max(axis=0), -tj.min(axis=0))
            ss_out = np.einsum("ip,ik,kp->p", c, self.gram[j], c)
            ss_tot = ss_out + 2 * jr * (self.h[j] @ c) + jr**2 * self.q2[j]
            np.multiply.outer(self.qdd_s[j], jr.astype(self.dtype), out=buf)
            buf += tj
            moving = buf[:mv]
            pos = np.maximum(moving, 0)
            ss_pos = np.einsum("tp,tp->p", pos, pos, dtype=np.float64)
            mx = np.maximum(moving.max(axis=0, initial=0.0), 0)
            mn = np.maximum(-moving.min(axis=0, initial=0.0), 0)
            if mv < n_t:
                rest = buf[mv:]
                ss_rest = np.einsum("tp,tp->p", rest, rest, dtype=np.float64)
                rest_peak = np.abs(rest).max(axis=0)
            else:
                ss_rest, rest_peak = 0.0, 0.0
            ss_neg = np.maximum(ss_tot - ss_pos - ss_rest, 0)
            f_mot, f_gen = 1 / (r * eta), eta / r
            motor_peak = np.maximum(np.maximum(f_mot * mx, f_gen * mn), f_mot * rest_peak)
            motor_rms = np.sqrt((f_mot**2 * (ss_pos + ss_rest) + f_gen**2 * ss_neg) / n_t)
            speed = r * self.qd_max[j]
            k = 6 * j
            g[:, k] = motor_peak / drives["t_peak"][j] - 1
            g[:, k + 1] = motor_rms / drives["t_rated"][j] - 1
            g[:, k + 2] = speed / drives["w_max"][j] - 1
            g[:, k + 3] = speed / drives["in_w_max"][j] - 1
            g[:, k + 4] = out_peak / drives["out_peak"][j] - 1
            g[:, k + 5] = np.sqrt(ss_out / n_t) / drives["out_rated"][j] - 1
            if self.need_energy:
                energy += np.einsum("tp,t->p", pos, self.w_s[j][:mv], dtype=np.float64) / eta
        if self.stress:
            k = 6 * n
            limit = sp.yield_pa / self.settings.safety_factor
            for t, wr in enumerate(self.wrench):
                inv_a = (1 / tubes["area"][t]).astype(self.dtype)
                inv_wb = (1 / tubes["w_bend"][t]).astype(self.dtype)
                sigma, tau = _section_stress(wr, cd, inv_a, inv_wb)
                vm2 = (sigma * sigma + 3 * tau * tau).max(axis=0)
                g[:, k + t] = np.sqrt(vm2.astype(np.float64)) / limit - 1
        return sp.total_mass(X, drives, tubes), energy, g


def _hypot(a, b):
    """sqrt(a^2 + b^2) in place in a (np.hypot is several times slower)."""
    a *= a
    b *= b
    a += b
    return np.sqrt(a, out=a)


def _section_stress(wr, c, inv_a, inv_wb):
    """Normal and shear stress at the outer fibre of a tube root, conservatively combined:
    sigma = |N|/A + M_b/W_b, tau = |T|/W_t + 2 V/A (W_t = 2 W_b; 2 V/A is the peak shear of
    a thin-walled tube)."""
    comp = [wr[k] @ c for k in range(6)]           # axial, two shear forces, torsion, bending
    sigma = _hypot(comp[4], comp[5])
    sigma *= inv_wb
    np.abs(comp[0], out=comp[0])
    comp[0] *= inv_a
    sigma += comp[0]
    tau = _hypot(comp[1], comp[2])
    tau *= 2 * inv_a
    np.abs(comp[3], out=comp[3])
    comp[3] *= inv_wb / 2
    tau += comp[3]
    return sigma, tau
