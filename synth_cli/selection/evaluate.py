"""Vectorized evaluation of a whole population of drive-train and link-geometry designs.

With the kinematics fixed, joint torques are affine in the design quantities c (see `space`):
tau(t) = Phi_beta(t) K (delta_0 + A c). The product Phi_beta K [A, delta_0] is formed once, its
rows joint by joint and pre-multiplied by sign(qd), so that for all samples and all designs the
torques are one matrix-matrix product; a positive entry then means the drive delivers power
(motoring), a negative one that it absorbs power (generating). A sample where qd = 0 enters
twice, with + and - sign, so its |tau| is always counted with the (larger) motoring factor.

Per joint: gear output torque tau; with the reflected inertia r^2 J qdd added, the motor torque
is tau_tot / (r eta) when motoring and tau_tot eta / r when generating; motor speed r |qd|.
Sums of squares of tau and tau_tot over all samples are exact quadratic forms in c, so only the
motoring part needs a pass over the samples. Stresses come from the joint wrenches, also affine
in c, rotated into each tube's frame once.

In float32 (the GA's evaluations) the passes over the samples run compiled (`kernel.py`: the
same operations in the same order, so the same bits as the numpy code kept here for float64,
the accuracy model and machines without a C compiler).
"""

from __future__ import annotations

import ctypes
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from ..chain import JointType
from ..errors import ConfigError
from .accuracy import AccuracyEvaluator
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
    deflection_m: np.ndarray | None = None   # worst tool-point deviation (accuracy model)

    @property
    def cv(self) -> np.ndarray:
        return np.maximum(self.G, 0).sum(axis=1)

    @property
    def feasible(self) -> np.ndarray:
        return np.all(self.G <= 0, axis=1)

    def objective(self, objective: Objective) -> np.ndarray:
        """The values of one objective, one per design."""
        return {Objective.MASS: self.mass_kg, Objective.ENERGY: self.energy_j,
                Objective.DEFLECTION: self.deflection_m}[objective]

    def objectives(self, objectives) -> np.ndarray:
        return np.stack([self.objective(o) for o in objectives], axis=1)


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


@dataclass(frozen=True, eq=False)
class _Precomputed:
    """What an evaluator derives from the stack and the design space in float64, whatever its
    dtype (shared by the float32 and float64 evaluators of one problem, `select._retyped`)."""

    aug: np.ndarray                  # 10 n x (n_c + 1)
    m: np.ndarray                    # n x rows x (n_c + 1): signed torque rows
    qdd_s: np.ndarray                # n x rows
    w_s: np.ndarray                  # n x rows
    gram: np.ndarray                 # 2 x n x n_cc x n_cc (moving, rest)
    h: np.ndarray
    q2: np.ndarray
    gram_out: np.ndarray
    row_counts: tuple                # (moving, rest) per joint
    torque_rows: tuple               # (row_of, row_sign), for the accuracy model
    qd_max: np.ndarray
    wrench: tuple                    # per tube 4 x N x n_cc (empty without stress)


def _precompute(stack, space: DesignSpace, weights, stress: bool) -> _Precomputed:
    q, qd, qdd = stack.q, stack.qd, stack.qdd
    n_t, n = q.shape
    aug = np.column_stack([space.A, space.delta0])          # 10 n x (n_c + 1)
    phi_c = stack.phi_beta @ (stack.K @ aug)                  # N x n x (n_c + 1)
    rest = qd == 0
    sign = np.where(qd < 0, -1.0, 1.0)
    n_rows = n_t + int(rest.sum(axis=0).max())
    m = np.zeros((n, n_rows, aug.shape[1]))
    qdd_s, w_s = np.zeros((n, n_rows)), np.zeros((n, n_rows))
    n_cc = aug.shape[1]
    gram = np.zeros((2, n, n_cc, n_cc))                       # moving, rest
    h, q2 = np.zeros((2, n, n_cc)), np.zeros((2, n))
    row_of, row_sign = np.zeros((n_t, n), dtype=np.int64), np.ones((n_t, n))
    row_counts = []                                            # (moving, rest) per joint
    for j in range(n):
        mov, rst = np.flatnonzero(~rest[:, j]), np.flatnonzero(rest[:, j])
        k, r = mov.size, rst.size
        row_counts.append((k, r))
        # where sample t of joint j sits in the rows, and its sign (for the accuracy model)
        row_of[mov, j], row_sign[mov, j] = np.arange(k), sign[mov, j]
        row_of[rst, j] = k + np.arange(r)
        # moving rows times sign(qd); rest rows twice, with + and - sign; zero padding
        m[j, :k] = sign[mov, j, None] * phi_c[mov, j]
        m[j, k:k + r], m[j, k + r:k + 2 * r] = phi_c[rst, j], -phi_c[rst, j]
        qdd_s[j, :k] = sign[mov, j] * qdd[mov, j]
        qdd_s[j, k:k + r], qdd_s[j, k + r:k + 2 * r] = qdd[rst, j], -qdd[rst, j]
        if weights is not None:
            w_s[j, :k] = np.abs(qd[mov, j]) * weights[mov]
        for a, rows in enumerate((slice(0, k), slice(k, k + r))):
            gram[a, j] = m[j, rows].T @ m[j, rows]
            h[a, j] = m[j, rows].T @ qdd_s[j, rows]
            q2[a, j] = qdd_s[j, rows] @ qdd_s[j, rows]
    wrench = []
    if stress:
        for i, rot in zip(space.tube_links, space.tube_rot):
            w = stack.phi_wrench[:, 6 * i:6 * i + 6, :] @ aug      # N x 6 x (n_c + 1)
            f, mom = rot @ w[:, :3], rot @ w[:, 3:]                # in the tube frame
            # axial force, torsion, two bending moments; transverse shear is left out
            wrench.append(np.stack([f[:, 0], mom[:, 0], mom[:, 1], mom[:, 2]]))  # 4 x N x n_cc
    return _Precomputed(aug, m, qdd_s, w_s, gram, h, q2, gram.sum(axis=0), tuple(row_counts),
                        (row_of, row_sign), np.abs(qd).max(axis=0), tuple(wrench))


class PopulationEvaluator:
    """Precomputes the regressors in the design quantities for one stack and design space.

    shared: an evaluator of the same stack and design space with the same stress and
    objectives settings (the same problem in another dtype, `select._retyped`): its float64
    precomputation is reused instead of being derived again (the same arrays).

    memo: the compiled passes remember their results per joint and per tube by their exact
    float32 inputs (`memo.py`) and compute only designs whose inputs are new: the same
    values; for the GA (`select_drivetrain`), whose designs share most of their genes (in the
    SCARA example about 55 % of the passes' work repeats an earlier input). Not with
    threads > 1 (the tables are not locked)."""

    def __init__(self, stack, space: DesignSpace, settings: SelectionSettings,
                 radius_limits=None, shared: "PopulationEvaluator | None" = None,
                 memo: bool = False):
        self.space, self.settings = space, settings
        self.memo = memo and settings.threads == 1
        self.radius_limits = radius_limits  # selection/clearance.py, None: no such rows
        self.stress = settings.stress and bool(space.tube_links)
        if self.stress and stack.phi_wrench is None:
            raise ConfigError("stress constraints need a regressor stack with wrenches")
        self.need_energy = Objective.ENERGY in settings.objectives
        dtype = np.dtype(settings.dtype)
        n_t, n = stack.q.shape
        self.n_samples = n_t
        weights = _time_weights(stack.t, n_t)
        if self.need_energy and weights is None:
            raise ConfigError("the energy objective needs the trajectory time samples t")
        if (shared is not None and shared.space is space and shared.stress == self.stress
                and shared.n_samples == n_t):
            pre = shared._pre
        else:
            pre = _precompute(stack, space, weights, self.stress)
        self._pre = pre
        self.gram, self.h, self.q2, self.gram_out = pre.gram, pre.h, pre.q2, pre.gram_out
        self.row_counts = list(pre.row_counts)
        self.n_rows = n_rows = pre.m.shape[1]
        self.m = np.ascontiguousarray(pre.m.reshape(n * n_rows, -1), dtype=dtype)
        self.qdd_s = np.ascontiguousarray(pre.qdd_s[:, :, None], dtype=dtype)
        self.w_s = pre.w_s.astype(dtype)
        self.qd_max = pre.qd_max
        self.dtype = dtype
        self.wrench = [np.ascontiguousarray(comp, dtype=dtype) for comp in pre.wrench]
        self.accuracy = None
        if settings.accuracy is not None or Objective.DEFLECTION in settings.objectives:
            self.accuracy = AccuracyEvaluator(stack, space, settings, pre.aug,
                                              torque_rows=pre.torque_rows)
        self.names = constraint_names(space, self.stress)
        if radius_limits is not None:
            self.names = self.names + radius_limits.names
        if self.accuracy is not None:
            self.names = self.names + self.accuracy.names

    def __call__(self, X) -> Evaluation:
        X = np.asarray(X, dtype=np.int64)
        if X.ndim != 2 or X.shape[1] != self.space.n_genes:
            raise ValueError(f"designs must be (P, {self.space.n_genes}) integer genes")
        step = self.settings.chunk
        blocks = [X[a:a + step] for a in range(0, X.shape[0], step)]
        if len(blocks) == 1:  # the parts as they are (a concatenation would copy them)
            mass, energy, g, deflection = self._block(blocks[0])
            return Evaluation(mass, energy, g, self.names, deflection)
        if self.settings.threads > 1 and len(blocks) > 1:
            with ThreadPoolExecutor(self.settings.threads) as pool:
                parts = list(pool.map(self._block, blocks))
        else:
            parts = [self._block(b) for b in blocks]
        energy = np.concatenate([p[1] for p in parts]) if self.need_energy else None
        deflection = (np.concatenate([p[3] for p in parts]) if self.accuracy is not None
                      else None)
        return Evaluation(np.concatenate([p[0] for p in parts]), energy,
                          np.concatenate([p[2] for p in parts]), self.names, deflection)

    def _quadratic(self, c, jr, a, form):
        """Sums over row set a (0 moving, 1 rest) of (M c + qdd' jr)^2, per joint (n x P);
        form: c^T gram[a] c."""
        return form + 2 * jr * (self.h[a] @ c) + jr**2 * self.q2[a][:, None]

    def _forms(self, c, lib):
        """c^T G c per joint and design for G = gram_out, gram[0], gram[1] (n x P each):
        np.einsum, or in one compiled call where einsum's path is one contraction (then the
        same sums in the same order)."""
        if lib is not None and _quadratic_path(c.shape, self.gram_out.shape) == ONE_CONTRACTION:
            from .kernel import quadratic_forms
            return np.split(quadratic_forms(lib, c, self._grams), 3)
        return [_quadratic_form(c, g) for g in (self.gram_out, self.gram[0], self.gram[1])]

    @cached_property
    def _grams(self):
        return np.ascontiguousarray(np.concatenate([self.gram_out, self.gram[0], self.gram[1]]))

    def _kernel(self):
        """The compiled float32 passes (`kernel.py`) when they apply: float32, no accuracy
        model (it reads the torque array itself)."""
        if self.dtype != np.float32 or self.accuracy is not None:
            return None
        from .kernel import kernel
        return kernel()

    def _rows64(self):
        """The compiled float64 passes over the torque array (`kernel.loop3_rows64`) when
        they apply: float64, not one design (numpy then sums in another order)."""
        if self.dtype != np.float64:
            return None
        from .kernel import kernel
        return kernel()

    @cached_property
    def _compiled_rows(self):
        """The torque rows and each tube's stress rows in the kernel's layout (built once)."""
        from .kernel import StressRows, TorqueRows
        n_mov, n_rest = zip(*self.row_counts)
        return (TorqueRows(self.m, self.qdd_s, self.w_s, n_mov, n_rest),
                [StressRows(comp) for comp in self.wrench])

    @cached_property
    def _ga_block(self):
        """The remembered passes' tables and work arrays (`memo.GABlock`), or None without
        their library."""
        from .memo import GABlock, memo_kernel
        lib = memo_kernel()
        if lib is None:
            return None
        torque, stress = self._compiled_rows
        return GABlock(lib, torque, stress, self.q2, self.qd_max, self._grams)

    def _torque_compiled(self, lib, c, jr):
        from .kernel import torque_pass
        tmax, tmin, mx, mn, ss_pos, pos_w = torque_pass(  # c, jr rounded to float32 there
            lib, self._compiled_rows[0], c, jr, self.need_energy)
        return (np.maximum(tmax, -tmin), np.maximum(mx, 0), np.maximum(-mn, 0),
                ss_pos.astype(np.float64), pos_w)

    def _torque_numpy(self, X, c, tubes, jr):
        n, rows, p = self.space.n, self.n_rows, X.shape[0]
        cd = c.astype(self.dtype)
        tau = (self.m @ cd).reshape(n, rows, p)               # all joints, samples, designs
        # the accuracy model reads the output torques before tau is changed in place below
        acc = self.accuracy(X, c, tubes, tau) if self.accuracy is not None else None
        lib = self._rows64()
        if lib is not None and p > 1:   # the passes below in one compiled pass, same bits
            from .kernel import rows64
            omax, omin, tmax, tmin, ss_pos, pos_w = rows64(
                lib, tau, self.qdd_s[:, :, 0], self.w_s if self.need_energy else None, jr)
            return (np.maximum(omax, -omin), np.maximum(tmax, 0), np.maximum(-tmin, 0), ss_pos,
                    pos_w if self.need_energy else None, acc)
        out_peak = np.maximum(tau.max(axis=1), -tau.min(axis=1))
        tau += self.qdd_s * jr.astype(self.dtype)[:, None, :]  # + reflected rotor inertia
        mx = np.maximum(tau.max(axis=1), 0)
        mn = np.maximum(-tau.min(axis=1), 0)
        pos = np.maximum(tau, 0, out=tau)
        ss_pos = np.einsum("jtp,jtp->jp", pos, pos).astype(np.float64)
        pos_w = np.einsum("jtp,jt->jp", pos, self.w_s) if self.need_energy else None
        return out_peak, mx, mn, ss_pos, pos_w, acc

    def _block_remembered(self, X, lib, gb):
        """`_block` of the compiled path in one call of `memo.loop3_ga_block` (the
        remembered passes and the constraint rows; the same values): only the gathers, the
        quadratic forms and h c are computed here."""
        sp, n, p = self.space, self.space.n, X.shape[0]
        mt, tt = sp.drive_tables(X)
        drives, tubes = sp.drive_properties(X, (mt, tt)), sp.tube_properties(X)
        c = sp.quantities_and_one(X, drives, tubes)
        jr = drives["j_reflected"]
        arrays, addr = gb.work(p, c.shape[0])
        arrays["c32"][...] = c                                  # astype's rounding
        arrays["jr32"][...] = jr
        c_addr = c.ctypes.data
        if _quadratic_path(c.shape, self.gram_out.shape) == ONE_CONTRACTION:
            lib.loop3_quadratic(gb.grams.shape[0], c.shape[0], p, c_addr, gb.fixed[2],
                                addr["forms"])                  # kernel.quadratic_forms
        else:
            arrays["forms"][...] = np.concatenate(
                [_quadratic_form(c, g) for g in (self.gram_out, self.gram[0], self.gram[1])])
        hc = arrays["hc"]
        np.matmul(self.h[0], c, out=hc[0])
        np.matmul(self.h[1], c, out=hc[1])
        n_tubes = gb.n_tubes if self.stress else 0
        lim = self.radius_limits
        width = 6 * n + n_tubes + (len(lim.names) if lim is not None else 0)
        g = np.empty((p, width))
        gb.torque.reserve(gb.lib, p)
        gb.stress.reserve(gb.lib, p)
        rows = gb.rows
        area = np.ascontiguousarray(tubes["area"], dtype=np.float64)
        w_bend = np.ascontiguousarray(tubes["w_bend"], dtype=np.float64)
        gb.lib.loop3_ga_block(
            n, p, float(self.n_samples), *rows.ptrs, rows.qdd_ptr,
            rows.w_ptr if self.need_energy else None, addr["c32"], addr["jr32"], addr["tp"],
            gb.buf_ptr, gb.torque.address, addr["ints"], addr["fwork"], addr["forms"],
            addr["hc"], gb.fixed[0], jr.ctypes.data, mt.ctypes.data, tt.ctypes.data,
            gb.fixed[1], g.ctypes.data, width, n_tubes, ctypes.addressof(gb.tubes),
            gb.stress.address, c_addr, area.ctypes.data, w_bend.ctypes.data,
            sp.yield_pa / self.settings.safety_factor, addr["sbest"])
        energy = None
        if self.need_energy:
            energy = (arrays["tp"][5].astype(np.float64) / drives["eta"]).sum(0)
        if lim is not None:
            g[:, 6 * n + n_tubes:] = lim.constraints(tubes["R"], sp.housings(X) if lim.drives
                                                     else None)
        return sp.total_mass(X, drives, tubes), energy, g, None

    def _block(self, X):
        sp, n_t = self.space, self.n_samples
        n, p = sp.n, X.shape[0]
        lib = self._kernel() if p > 1 else None  # one design: numpy's matrix-vector sums
        if lib is not None and self.memo and self._ga_block is not None:
            return self._block_remembered(X, lib, self._ga_block)
        drives, tubes = sp.drive_properties(X), sp.tube_properties(X)
        c = sp.quantities_and_one(X, drives, tubes)
        r, eta, jr = drives["ratio"], drives["eta"], drives["j_reflected"]
        stress_rows = self._compiled_rows[1] if lib is not None else None
        if lib is not None:
            out_peak, mx, mn, ss_pos, pos_w = self._torque_compiled(lib, c, jr)
            acc = None
        else:
            out_peak, mx, mn, ss_pos, pos_w, acc = self._torque_numpy(X, c, tubes, jr)
        ss_out, form_mov, form_rest = self._forms(c, lib)
        ss_rest = self._quadratic(c, jr, 1, form_rest)
        ss_neg = np.maximum(self._quadratic(c, jr, 0, form_mov) - (ss_pos - ss_rest), 0)
        f_mot, f_gen = 1 / (r * eta), eta / r
        motor_peak = np.maximum(f_mot * mx, f_gen * mn)   # f_gen <= f_mot: rest rows are exact
        motor_rms = np.sqrt((f_mot**2 * ss_pos + f_gen**2 * ss_neg) / n_t)
        speed = r * self.qd_max[:, None]
        g = np.empty((p, n, 6))
        g[:, :, 0] = (motor_peak / drives["t_peak"]).T
        g[:, :, 1] = (motor_rms / drives["t_rated"]).T
        g[:, :, 2] = (speed / drives["w_max"]).T
        g[:, :, 3] = (speed / drives["in_w_max"]).T
        g[:, :, 4] = (out_peak / drives["out_peak"]).T
        g[:, :, 5] = (np.sqrt(ss_out / n_t) / drives["out_rated"]).T
        g = g.reshape(p, 6 * n) - 1
        energy = None
        if self.need_energy:
            energy = (pos_w.astype(np.float64) / eta).sum(0)
        if self.stress:
            limit = sp.yield_pa / self.settings.safety_factor
            vm = np.empty((len(self.wrench), p))
            area, w_bend = tubes["area"], tubes["w_bend"]
            for t, comp in enumerate(self.wrench):
                if lib is None:
                    vm[t] = _von_mises_peak(comp, c, area[t], w_bend[t], self.dtype)
                else:  # _von_mises_peak's compiled chain, only c's rows the tube uses scaled
                    from .kernel import stress_peaks
                    vm[t] = np.sqrt(stress_peaks(lib, stress_rows[t], c, area[t],
                                                 w_bend[t]).astype(np.float64))
            g = np.hstack([g, (vm / limit - 1).T])
        if self.radius_limits is not None:
            lim = self.radius_limits
            g = np.hstack([g, lim.constraints(tubes["R"], sp.housings(X) if lim.drives
                                              else None)])
        deflection = None
        if acc is not None:
            g_acc, deflection = acc
            g = np.hstack([g, g_acc])
        return sp.total_mass(X, drives, tubes), energy, g, deflection


ONE_CONTRACTION = ["einsum_path", (0, 1, 2)]


@lru_cache(maxsize=64)
def _quadratic_path(c_shape, g_shape):
    """np.einsum's own (greedy) contraction path for these shapes, found once."""
    return np.einsum_path("ip,jik,kp->jp", np.empty(c_shape), np.empty(g_shape),
                          np.empty(c_shape), optimize=True)[0]


def _quadratic_form(c, gram):
    """c_p^T gram_j c_p per joint j and design p (n x P): np.einsum with optimize=True,
    the path looked up instead of searched on every call (the same operations)."""
    return np.einsum("ip,jik,kp->jp", c, gram, c,
                     optimize=_quadratic_path(c.shape, gram.shape))


def _von_mises_peak(comp, c, area, w_bend, dtype, compiled=None):
    """max over samples of the von Mises stress at the outer fibre of a tube root, per design.

    sigma = |N| / A + M_b / W_b (axial force and bending), tau = |T| / W_t (torsion, W_t = 2
    W_b); transverse shear is zero where the bending stress peaks and is left out. The section
    properties scale the columns of c, so each stress component is one matrix product;
    `compiled` (float32 only: the kernel and the tube's `kernel.StressRows`): the same chain in
    one compiled pass (`kernel.stress_pass`)."""
    ca, cb = (c / area).astype(dtype), (c / w_bend).astype(dtype)
    ct = (c * (np.sqrt(3.0) / (2 * w_bend))).astype(dtype)
    if compiled is not None:
        from .kernel import stress_pass
        return np.sqrt(stress_pass(*compiled, ca, ct, cb).astype(np.float64))
    axial = np.abs(comp[0] @ ca)
    bend_a = comp[2] @ cb
    bend_b = comp[3] @ cb
    torsion = comp[1] @ ct
    bend_a *= bend_a
    bend_b *= bend_b
    bend_a += bend_b
    sigma = np.sqrt(bend_a, out=bend_a)
    sigma += axial
    sigma *= sigma
    torsion *= torsion
    sigma += torsion
    return np.sqrt(sigma.max(axis=0).astype(np.float64))
