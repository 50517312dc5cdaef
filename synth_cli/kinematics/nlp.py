"""The loop-2 NLP of one structure and task: built once in SX, solved from many starts.

Decision variables: rho (link parameters and base placement), and at each of the M keypoints
q, qd / v_ref, qdd / a_ref (lifted velocities and accelerations) and tau / t_ref (the model
torques, with a row tau = invdyn per keypoint). Constraints per keypoint:
pose (position rows / L, orientation as tan(theta/2) u), J qd = xd, J qdd + Jd qd = xdd, the
orientation error below 120 degrees, the conditioning bound mu >= mu_min with
mu = sign det(Js) / (|Js|_F^2 / n)^(n/2) (Js: task rows, translational rows / L; sign fixed per
start, so all keypoints stay on one branch), and a Hermite step bound between consecutive
keypoints. The NLP parameters are the sign and the nominal link model (`NominalLinks.vector`:
tube densities and drive masses), so one NLP serves every round of the pipeline.

Joint limits are travel ranges: where a joint's range sits is a design choice (how the drive
is mounted), so each joint has a decision variable c (the centre of its window) and
q - c must stay inside the task's range shifted to zero mean. The candidate's chain gets the
shift in its joint offsets, so its q lies inside the task's [lo, hi].

With bodies, g ends with their clearance rows (in the NLP of an active set: some of them,
some pairs as separating planes; kinematics/rowfns.py owns their functions,
kinematics/activeset.py chooses the sets); kinematics/sparse.py assembles the sparse
derivatives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, partial

import casadi as ca
import numpy as np

from ..bodies import RobotBodies
from ..chain import Placement, is_joint_marker
from ..dof import TaskDoF
from ..errors import ConfigError
from ..structures import Structure
from ..symbolic import build_model
from ..task.schema import Hessian, Task
from ..task.trajectory import Trajectory
from . import separation as pl
from .kernels import kernels
from .nominal import NominalLinks, nominal_delta
from .plane import ToolPlane, tool_plane
from .rowfns import RowFunctions
from .sparse import determinant, mapped_block, mapped_hessian, nonzeros, scatter, triplet
from .toolframe import UP, heading_axis, tool_placement

CONDITION_MARGIN = 0.8  # the NLP bounds the condition number by this fraction of the limit
JOINT_MARGIN = 0.01  # the NLP keeps q this fraction of the range inside the limits
BRANCH_STEP = 0.1  # rad or m: Hermite step defect between consecutive keypoints
MAX_ROW_SETS = 8  # NLPs with a subset of the clearance rows kept per problem (`nlp_rows`)
LENGTH_KEYS = ("a", "b", "d")
# the solvers evaluate the compiled keypoint g where there is one (`_nlpsol`); False: the
# virtual machine's (the same values bit for bit)
COMPILED_G = True
SIZE_SMOOTHING_M = 0.01  # |l| ~ sqrt(l^2 + eps^2) in the size term (a sharper kink stalls IPOPT)
# IPOPT from a screened start: a smaller initial barrier parameter than IPOPT's 0.1 (the starts
# solve the inverse kinematics at every keypoint). Measured on every 3rd 3T1R, every 40th 3T3R
# and all 2T1R structures, 8 starts each: 25 / 20 / 12 % fewer iterations, as many or more
# starts converged, the same best optimum for every structure (1e-4 was no better).
COLD_IPOPT = {"ipopt.mu_init": 1e-3}
# IPOPT options of the NLPs with clearance rows or separating planes only (`nlp_rows`, `nlp`;
# after COLD_IPOPT, before WARM_IPOPT in the warm ones); {} switches it off (those NLPs then
# solve with the options of the one without rows). No minimum of iterative-refinement steps
# per linear solve and no second-order corrections: their augmented systems (planes: 4
# variables and 5 rows per pair and keypoint) make each backsolve dear. scara_cell, every
# 3rd structure, bodies on, interleaved: 21.7-22.6 against 24.8-24.9 s CPU, 3839 against
# 3956 iterations; whole runs of the three small examples and a 3T3R sample keep every
# status, the objectives' median relative difference <= 1e-10, the same five best
# (docs/performance.md "Issue 12: the bodies-on overhead"). The NLP without rows (every
# start's first solve, and every solve of a task without bodies) does not get them.
ROWS_IPOPT: dict = {"ipopt.min_refinement_steps": 0, "ipopt.max_soc": 0}
# IPOPT from an earlier optimum (benchmarks/loop2.py --rounds: 7-16 instead of 13-150 iterations):
# the pipeline's rounds 2-3 and other warm starts; per task DoF, read when a solver is built.
# For 2T1R mu_init 1e-6 instead of 1e-4 (docs/performance.md "Issue 15: IPOPT options of loop
# 2", benchmarks/ipopt_options.py: 16 % fewer iterations in rounds 2-3, objectives equal to
# 1e-12). Not for 3T1R (no fewer iterations on its sample) nor 3T3R: there 18-32 % fewer
# iterations in rounds 2-3 (2-3 % of a whole run), but 2 of 19 sampled structures ended worse
# (by 1.5e-4 and 0.44 %) and none better: a warm start then stays near an optimum that a
# larger mu_init leaves for a better one. The switch: WARM_IPOPT = dict.fromkeys(TaskDoF,
# WARM_IPOPT_BEFORE) restores the options before.
WARM_IPOPT_BEFORE = {"ipopt.mu_init": 1e-4, "ipopt.bound_push": 1e-6, "ipopt.bound_frac": 1e-6}
WARM_IPOPT = {TaskDoF.PLANAR: dict(WARM_IPOPT_BEFORE, **{"ipopt.mu_init": 1e-6}),
              TaskDoF.SCHOENFLIES: WARM_IPOPT_BEFORE,
              TaskDoF.GENERAL: WARM_IPOPT_BEFORE}
# MUMPS' fill-reducing ordering of IPOPT's KKT systems (ICNTL(7), IPOPT's mumps_pivot_order;
# its default 7 lets MUMPS choose), per task DoF, in every loop-2 solver (cold, rows, warm).
# 3T3R: METIS (5). The KKT systems of the 6-joint chains (500-1600 variables, rho coupling every
# keypoint) factor with less fill; factorization is most of an IPOPT iteration there. 3T3R
# sample of benchmarks/ipopt_options.py, interleaved: 18 % less CPU, 1 % fewer iterations, no
# best objective worse; whole 3T3R rerun: 323/323 statuses, 11 of 129 objectives moved by more
# than 1e-6 (7 worse, 4 better; S6RRRRRR9 from first to fifth), docs/performance.md "Issue 15:
# MUMPS' ordering". The 4-joint and 3-joint chains gain nothing measurable (scara_cell samples;
# all 10 planar structures, three repeats: within 2 %) and keep MUMPS' choice. The switch:
# MUMPS_ORDER = dict.fromkeys(TaskDoF, {}) gives the solvers of before.
MUMPS_ORDER = {TaskDoF.PLANAR: {}, TaskDoF.SCHOENFLIES: {},
               TaskDoF.GENERAL: {"ipopt.mumps_pivot_order": 5}}


def mu_bound(kappa: float, n: int) -> float:
    """Largest mu = prod(sigma) / mean(sigma^2)^(n/2) of any n x n matrix with condition
    number kappa; mu >= mu_bound(kappa) therefore implies cond <= kappa."""
    if n == 1:
        return 1.0
    s = np.linspace(1.0, kappa, 20001)
    mu = kappa * s ** (n - 2) / ((kappa**2 + 1 + (n - 2) * s**2) / n) ** (n / 2)
    return float(mu.max())


@dataclass(frozen=True, eq=False)
class Keypoints:
    index: np.ndarray  # (M,) sample indices
    t_s: np.ndarray
    position_m: np.ndarray  # (M, 3)
    rotation: np.ndarray  # (M, 3, 3)
    twist: np.ndarray  # (M, 6)
    twist_rate: np.ndarray  # (M, 6)


def select_keypoints(traj: Trajectory, m: int) -> Keypoints:
    idx = np.unique(np.round(np.linspace(0, traj.n - 1, min(m, traj.n))).astype(int))
    return Keypoints(idx, traj.t_s[idx], traj.position_m[idx], traj.rotation[idx],
                     traj.twist[idx], traj.twist_rate[idx])


def _param_kinds(structure: Structure) -> dict[str, str]:
    kinds: dict[str, str] = {}
    for joint in structure.joints:
        for key, value in joint.entries().items():
            if isinstance(value, str) and not is_joint_marker(value):
                kinds.setdefault(value, key)
    return kinds


class Loop2Problem:
    """Everything of loop 2 that depends only on (structure, task): chain, bounds, the NLP."""

    def __init__(self, structure: Structure, task: Task, traj: Trajectory):
        self.structure, self.task, self.traj = structure, task, traj
        b = task.base
        free = lambda rng, name, value: name if rng[0] < rng[1] else value  # noqa: E731
        base = Placement(x=free(b.x_m, "base_x", b.x_m[0]), y=free(b.y_m, "base_y", b.y_m[0]),
                         z=free(b.z_m, "base_z", b.z_m[0]),
                         yaw="base_yaw" if b.yaw_free else b.yaw_rad)
        self.chain = structure.chain(base=base)
        self.n = self.chain.n
        self.dof: TaskDoF = task.dof
        self.nb = 4 * self.n  # a keypoint's block: q, qd, qdd, tau
        self.rows = list(task.dof.indices)
        self.n_trans = task.dof.n_translations
        if len(self.rows) != self.n:
            raise ConfigError(f"structure {structure.name} has {self.n} joints, a "
                              f"{task.dof.value} task needs {len(self.rows)}")
        self.length_m = task.conditioning.characteristic_length_m
        self.row_scale = np.array([1 / self.length_m] * self.n_trans + [1.0] * (self.n
                                                                            - self.n_trans))
        self.kp = select_keypoints(traj, task.solver.keypoints)
        self.m = len(self.kp.index)
        self.mu_min = mu_bound(CONDITION_MARGIN * task.conditioning.max_condition, self.n)
        self._bounds()
        # the tool frame (kinematics/toolframe.py); bounds do not depend on it
        tool = tool_placement(self.chain, (self.rho_lo + self.rho_hi) / 2, task.dof,
                              task.tool_offset_m)
        self.chain = structure.chain(base=base, ee=tool)
        self.model = build_model(self.chain)
        self.bodies = RobotBodies(self.chain, task.bodies, task.payload.com_m)
        self.environment = task.environment
        ts = traj.twist[:, self.rows] * self.row_scale
        tr = traj.twist_rate[:, self.rows] * self.row_scale
        self.v_ref = max(float(np.abs(ts).max()), 1e-2)
        self.a_ref = max(float(np.abs(tr).max()), 1e-2)
        # the clearance rows and separating planes (kinematics/rowfns.py): they follow all
        # other constraints of g (`_build`)
        self.rowfns = RowFunctions(self)

    # -- bounds --------------------------------------------------------------------------
    def _bounds(self):
        kinds = _param_kinds(self.structure)
        t, lo, hi = self.task, [], []
        self.length_params = [p for p in self.chain.params if kinds.get(p) in LENGTH_KEYS]
        for p in self.chain.params:
            kind = kinds.get(p)
            if p in ("base_x", "base_y", "base_z"):
                rng = getattr(t.base, f"{p[-1]}_m")
            elif p == "base_yaw":
                rng = (-2 * math.pi, 2 * math.pi)
            elif kind == "a":
                rng = t.link_lengths.a_m
            elif kind in ("b", "d"):
                rng = t.link_lengths.d_m
            else:
                try:
                    rng = self.structure.bounds_of(p)
                except KeyError:
                    rng = (-math.pi, math.pi)
            lo.append(rng[0])
            hi.append(rng[1])
        self.rho_lo, self.rho_hi = np.array(lo), np.array(hi)
        jl = t.joint_limits
        lims = [jl.revolute_rad if j.type.value == "R" else jl.prismatic_m
                for j in self.chain.joints]
        self.q_lo = np.array([a for a, _ in lims])
        self.q_hi = np.array([b for _, b in lims])
        self.revolute = np.array([j.type.value == "R" for j in self.chain.joints])

    # -- numeric kinematics (shared with the start screening and the full IK) ----------------
    @cached_property
    def kin(self) -> ca.Function:
        """(q, rho) -> p (3), R (9, column-major), J (6 x n)."""
        s = self.model.sym
        _, t_ee = self.model.fk(s.q, s.rho)
        return ca.Function("kin", [s.q, s.rho], [t_ee[:3, 3], ca.reshape(t_ee[:3, :3], 9, 1),
                                                 self.model.jacobian(s.q, s.rho)])

    @cached_property
    def plane(self) -> ToolPlane | None:
        """2T1R: the tool height as an affine function of rho and the task plane's height
        (kinematics/plane.py); None for 3T1R/3T3R (their z is a task row) and for a 2T1R
        chain whose height does not depend on rho."""
        if self.dof is not TaskDoF.PLANAR:
            return None
        s = self.model.sym  # the task plane: z = 0 (task/schema.py)
        return tool_plane(self.kin, s.q, s.rho, self.rho_lo, self.rho_hi,
                          float(self.traj.position_m[0, 2]), self.q_lo, self.q_hi)

    @cached_property
    def jdq(self) -> ca.Function:
        return self.model.jdot_qd

    @cached_property
    def heading_axis(self) -> np.ndarray:
        """2T1R/3T1R: a unit vector fixed in the end-effector frame that stays horizontal (the
        world vertical is constant in that frame for these structures); its angle about z is
        the yaw compared with the task's. The frame's x axis when it is horizontal."""
        rho = (self.rho_lo + self.rho_hi) / 2
        _, r9, _ = self.kin(np.zeros(self.n), rho)
        return heading_axis(np.asarray(r9).reshape(3, 3, order="F").T @ UP)

    # -- NLP -----------------------------------------------------------------------------
    # The NLP is a sum over keypoints: every nonlinear constraint and objective term of a
    # keypoint depends only on rho, the window centres c and that keypoint's block (q, qd,
    # qdd, tau). Its functions are built once for a generic keypoint (the keypoint's pose and
    # twist are inputs), mapped over the M keypoints and their derivatives scattered into the
    # NLP's sparse Jacobian and Hessian (kinematics/sparse.py). IPOPT gets these as grad_f,
    # jac_g and hess_lag: the same derivatives as CasADi's own SX NLP (which colours the whole
    # Hessian symbolically: 3.7 s and 3.3 M instructions for a 6R), for a build of about 0.1 s.
    def _keypoint_terms(self, q, qd, qdd, rho, sign, data, delta, tk: "TaskInputs"):
        """One keypoint's equalities, orientation measure, conditioning measure mu, model
        torques and condition index; `data` = (position, rotation 3 x 3, twist, twist rate)
        of the keypoint, `tk` the task's quantities (numbers or symbols)."""
        rows, nt = self.rows, self.n_trans
        pos, rd, twist, twist_rate = data
        p, r9, jac = self.kin(q, rho)
        rot = ca.reshape(r9, 3, 3)
        eq = [(p - pos)[:nt] / tk.length]
        if self.dof is TaskDoF.GENERAL:
            re = rd.T @ rot
            tr = re[0, 0] + re[1, 1] + re[2, 2]
            eq.append(ca.vertcat(re[2, 1] - re[1, 2], re[0, 2] - re[2, 0],
                                 re[1, 0] - re[0, 1]) / (1 + tr))
            ori = tr  # >= 0
        else:
            x, xd = rot @ tk.heading, rd[:, 0]
            c = ca.dot(x, xd)
            eq.append((xd[0] * x[1] - xd[1] * x[0]) / (1 + c))
            ori = c  # >= -1/2
        scale = ca.vertcat(*([1 / tk.length] * nt + [1.0] * (self.n - nt)))
        js = ca.diag(scale) @ jac[rows, :]
        jdqd = self.jdq(q, qd, rho)[rows]
        eq.append((js @ qd - scale * twist[rows]) / tk.v_ref)
        eq.append((js @ qdd + scale * jdqd - scale * twist_rate[rows]) / tk.a_ref)
        n = self.n
        fro2 = ca.sumsqr(js) / n
        det = determinant(js)
        mu = sign * det / fro2 ** (n / 2)
        cond_index = fro2 / (det**2) ** (1.0 / n)
        tau = self.model.invdyn(q, qd, qdd, rho, tk.gravity, delta)
        return ca.vertcat(*eq), ori, mu, tau, cond_index

    def parameters(self, links: NominalLinks, sign: int) -> np.ndarray:
        """The NLP's p: the determinant sign, then the nominal link model."""
        return np.concatenate([[float(sign)], links.vector(self.n)])

    def _delta(self, rho, centre, links, tk: "TaskInputs"):
        return nominal_delta(self.chain, rho, tk.mass, tk.com, tk.inertia, links,
                             travel_shift=centre - tk.q_mid)

    @cached_property
    def task_inputs(self) -> np.ndarray:
        """The keypoint functions' `task` input (`TaskInputs` layout): every quantity of the
        task they depend on, so that they depend on the chain only and one compiled set serves
        every task of that chain."""
        t, w, m, n = self.task, self.task.objective, self.m, self.n
        ic = np.asarray(t.payload.inertia_kgm2, dtype=float)
        heading = self.heading_axis if self.dof is not TaskDoF.GENERAL else np.zeros(3)
        return np.concatenate([
            [self.length_m, self.v_ref, self.a_ref, w.effort_reference_nm], t.gravity_m_s2,
            [t.payload.mass_kg], t.payload.com_m, ic[[0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]],
            heading, (self.q_lo + self.q_hi) / 2,
            [w.effort, w.joint_velocity, w.condition, m * n, m]]).astype(float)

    @cached_property
    def keypoint_data(self) -> np.ndarray:
        """(24, M): per keypoint position, rotation (column-major), twist, twist rate."""
        kp = self.kp
        return np.concatenate([kp.position_m, kp.rotation.transpose(0, 2, 1).reshape(-1, 9),
                               kp.twist, kp.twist_rate], axis=1).T

    @cached_property
    def _local(self) -> dict[str, ca.Function]:
        """SX functions of one keypoint, inputs (rc = [rho, c], block, data, sign, links, task):
        g (equalities, orientation, mu), its Jacobian in z = [rc, block], the keypoint's
        objective part and gradient, the triangle of the Lagrangian's Hessian (extra inputs
        lam, sigma), and the reported terms (model tau^2, qd^2, condition index)."""
        n, nr = self.n, self.chain.n_rho
        rc, blk = ca.SX.sym("rc", nr + n), ca.SX.sym("block", self.nb)
        data, sign, links = ca.SX.sym("data", 24), ca.SX.sym("sign"), ca.SX.sym("links", 2 * n)
        task = ca.SX.sym("task", TaskInputs.size(n))
        # entries that are zero for this task stay constant zeros: the functions keep the
        # structural zeros (the Hessian's sparsity, hence IPOPT's and MUMPS's path) they had
        # with the task's values as constants, and depend on the task only through which
        # entries are zero (e.g. gravity along z, a payload without offset)
        tk = TaskInputs.of(ca.vertcat(*[task[i] if v != 0 else ca.SX(0) for i, v in
                                        enumerate(self.task_inputs)]), n)
        rho, centre = rc[:nr], rc[nr:]
        q, qd = blk[:n], tk.v_ref * blk[n:2 * n]
        qdd = tk.a_ref * blk[2 * n:3 * n]
        kp = (data[:3], ca.reshape(data[3:12], 3, 3), data[12:18], data[18:24])
        e, ori, mu, tau_model, ci = self._keypoint_terms(q, qd, qdd, rho, sign, kp,
                                                         self._delta(rho, centre, links, tk), tk)
        # lifted torques: the Hessian of sum tau^2 through tau(q, ...) is twice as large
        g = ca.vertcat(e, (tk.t_ref * blk[3 * n:] - tau_model) / tk.t_ref, ori, mu)
        # a zero weight drops its term exactly (the condition index is infinite where det J = 0)
        # a term with a zero weight is left out (so the functions depend on which weights are
        # zero: the Hessian's sparsity, hence IPOPT's path, stays as with constant weights);
        # the same operations as with the weights as constants: the same values bit for bit
        w = self.task.objective
        f = ca.SX(0)
        if w.effort:
            f += tk.w_effort * ca.sumsqr(blk[3 * n:]) / tk.mn
        if w.joint_velocity:
            f += tk.w_velocity * ca.sumsqr(qd) / tk.mn
        if w.condition:
            f += tk.w_condition * ci / tk.m
        z = ca.vertcat(rc, blk)
        lam, sigma = ca.SX.sym("lam", g.numel()), ca.SX.sym("sigma")
        ins = [rc, blk, data, sign, links, task]
        hess = ca.triu(ca.hessian(sigma * f + ca.dot(lam, g), z)[0])
        return {"g": ca.Function("kp_g", ins, [g]),
                "jac": ca.Function("kp_jac", ins, [g, ca.jacobian(g, z)]),
                "f": ca.Function("kp_f", ins, [f, ca.gradient(f, z)]),
                "hess": ca.Function("kp_hess", ins + [lam, sigma], [hess]),
                "terms": ca.Function("kp_terms", ins, [ca.sumsqr(tau_model), ca.sumsqr(qd),
                                                       ci])}

    def _size(self, rho):
        if not self.length_params:
            return type(rho)(0)
        return sum(ca.sqrt(rho[self.chain.params.index(p)] ** 2 + SIZE_SMOOTHING_M**2)
                   for p in self.length_params)

    def _objective(self, effort, size, velocity, cond_sum):
        """The weighted total from the four terms (sums over keypoints)."""
        w, m, n = self.task.objective, self.m, self.n
        total = w.size * size / self.length_m
        if w.effort:
            total += w.effort * effort / (m * n * w.effort_reference_nm**2)
        if w.joint_velocity:
            total += w.joint_velocity * velocity / (m * n)
        if w.condition:
            total += w.condition * (cond_sum / m - 1.0)
        return total

    @cached_property
    def _linear(self) -> ca.DM:
        """The linear constraints as a constant matrix A (g_lin = A x): the Hermite step defect
        between consecutive keypoints, then each keypoint's q - c (travel windows), then for
        2T1R the tool height a . rho / L (one row, `plane`)."""
        x = ca.SX.sym("x", self.nx)
        qs, qds, qdds, _ = self.split(x)
        centre = x[self.chain.n_rho:self.chain.n_rho + self.n]
        steps = []
        for k in range(1, self.m):
            dt = float(self.kp.t_s[k] - self.kp.t_s[k - 1])
            steps.append(qs[k] - qs[k - 1] - dt / 2 * (qds[k - 1] + qds[k])
                         - dt**2 / 12 * (qdds[k - 1] - qdds[k]))
        lin = ca.vertcat(*steps, *[qk - centre for qk in qs])
        if self.plane is not None:
            lin = ca.vertcat(lin, ca.dot(ca.DM(self.plane.a), x[:self.chain.n_rho])
                             / self.length_m)
        return ca.DM(ca.Function("lin", [x], [ca.jacobian(lin, x)])(np.zeros(self.nx)))

    @property
    def nx(self) -> int:
        return self.chain.n_rho + self.n + self.nb * self.m

    def _columns(self, k: int) -> np.ndarray:
        """Indices in x of keypoint k's local variables z = [rho, c, block k]."""
        nrc, b = self.chain.n_rho + self.n, self.nb
        return np.concatenate([np.arange(nrc), nrc + b * k + np.arange(b)])

    def _rows(self, k: int) -> np.ndarray:
        """Rows in g of keypoint k's local constraints (equalities, orientation, mu)."""
        neq = self._local["g"].numel_out(0) - 2
        return np.concatenate([k * neq + np.arange(neq),
                               [self.m * neq + k, self.m * (neq + 1) + k]])

    @cached_property
    def nlp(self):
        """(solver, objective-terms function (x, links) -> effort, size, velocity, cond,
        total; lbg, ubg) built once; solver p = `parameters(links, sign)`. g ends with the
        clearance rows (`rowfns`)."""
        return self._build(None)

    @cached_property
    def nlp_free(self):
        """`nlp` without the clearance rows (the same NLP when nothing is checked): the first
        solve of every start (kinematics/activeset.py)."""
        return self._build(()) if self.rowfns.n_clearance else self.nlp

    @cached_property
    def _kernels(self) -> dict[str, ca.Function]:
        """`_local` with the compiled keypoint functions where the mode allows (looked up
        once per problem, not per NLP: a look-up serializes the functions)."""
        return kernels(self.chain_key, self._local)

    # what depends neither on the bodies nor on the environment (nor on the links, the NLP's
    # parameters), with the NLP without clearance rows when both problems have such rows, or
    # every NLP when neither has any (`adopt`)
    SHARED = ("_local", "_kernels", "_tau_map", "_linear", "kin", "task_inputs",
              "keypoint_data", "heading_axis", "plane")
    SHARED_FREE = ("nlp_free", "warm_solver_free")
    SHARED_ALL = ("nlp", "nlp_free", "warm_solver", "warm_solver_free")

    def adopt(self, donor: "Loop2Problem") -> None:
        """Take over the parts `donor` has built that are the same for this problem: `donor`
        is the problem of the same structure, task and trajectory except for the bodies and
        the environment (the pipeline's rounds 2 and 3 change the bodies' sizes; the caller,
        `problems.cached_problem`, checks the keys). The same objects, hence the same NLPs,
        iterations and optima as when built anew."""
        for name in self.SHARED:
            if name in donor.__dict__:
                self.__dict__[name] = donor.__dict__[name]
        with_rows = bool(self.rowfns.n_clearance)
        if not donor._specs or with_rows != bool(donor.rowfns.n_clearance):
            return  # nothing built (a structure without screened starts), or other NLPs
        names, spec = (self.SHARED_FREE, ()) if with_rows else (self.SHARED_ALL, None)
        if spec not in donor._specs:
            return
        self._specs[spec] = donor._specs[spec]
        if spec in donor._solver_g:
            self._solver_g[spec] = donor._solver_g[spec]
        for name in names:
            if name in donor.__dict__:
                self.__dict__[name] = donor.__dict__[name]

    @cached_property
    def _subsets(self) -> dict:
        return {}

    def nlp_rows(self, cols: tuple[int, ...], warm: bool = False):
        """(solver, lbg, ubg, planes) of the NLP with only the clearance rows `cols` of every
        keypoint (indices into a keypoint's rows; built once per set and kept; the cold and
        the warm solver of a set share one NLP graph, as `nlp` and `warm_solver` do). The rows
        of a pair of a kind in `rowfns.PLANES` are its separating plane
        (kinematics/separation.py): `planes` lists those pairs (indices into
        `rowfns.plane_units`), and the solver's x is x (nx) followed by their variables
        (`rowfns.plane_x0`)."""
        key = (tuple(int(c) for c in cols), warm)
        if key not in self._subsets:
            if len(self._subsets) >= 2 * MAX_ROW_SETS:
                self._subsets.clear()
            unit = self.rowfns.plane_unit_of_row
            planes = tuple(sorted({int(unit[c]) for c in key[0] if unit[c] >= 0}))
            rows = tuple(c for c in key[0] if unit[c] < 0)
            spec_key = (rows, planes) if planes else rows
            other = self._subsets.get((key[0], not warm))
            if other is not None and spec_key in self._specs:  # built for the other solver
                lbg, ubg = other[1], other[2]
            else:
                lbg, ubg = self._build(rows, planes, terms=False, solver=False)[2:]
            solver = self._nlpsol(f"loop2_{self.structure.name}_rows" + ("_warm" if warm
                                                                         else ""),
                                  spec_key, WARM_IPOPT[self.dof] if warm else None)
            self._subsets[key] = (solver, lbg, ubg, planes)
        return self._subsets[key]

    def _plane_columns(self, k: int, nw: int) -> np.ndarray:
        """Indices in the NLP's x of keypoint k's [z, w] (w: nw plane variables)."""
        return np.concatenate([self._columns(k), self.nx + nw * k + np.arange(nw)])

    @cached_property
    def _head(self) -> ca.Function:
        """rho -> the objective's terms in rho alone (size, condition), their gradient and
        the triangle of their Hessian: the same in every NLP of the problem."""
        rho_sx = ca.SX.sym("rho", self.chain.n_rho)
        f0 = self.task.objective.size * self._size(rho_sx) / self.length_m
        if self.task.objective.condition:
            f0 -= self.task.objective.condition
        return ca.Function("head", [rho_sx], [f0, ca.gradient(f0, rho_sx),
                                               ca.triu(ca.hessian(f0, rho_sx)[0])])

    def _build(self, which: tuple[int, ...] | None, planes: tuple[int, ...] = (),
               terms: bool = True, solver: bool = True):
        """The NLP with the clearance rows `which` of every keypoint (None: all, (): none)
        and the separating planes of the self-collision rows `planes` (`nlp_rows`); its x is
        x (nx) followed by the planes' variables, keypoint-major. `terms`: also the
        objective-terms function (None without: `nlp_rows` does not return it). `solver`:
        also the (cold) solver (None without: the spec in `_specs` only)."""
        n, m, nr = self.n, self.m, self.chain.n_rho
        nrc, loc = nr + n, self._kernels
        neq = loc["g"].numel_out(0) - 2
        nw = pl.VARIABLES * len(planes)
        nx_all = self.nx + m * nw
        x_all, p = ca.MX.sym("x", nx_all), ca.MX.sym("p", 1 + 2 * n)
        x = x_all[:self.nx] if nw else x_all
        rc, blocks = x[:nrc], ca.reshape(x[nrc:], self.nb, m)
        w = ca.reshape(x_all[self.nx:], nw, m) if nw else None
        sign, links = p[0], p[1:]
        data = ca.DM(self.keypoint_data)
        shared = [True, False, False, True, True, True]
        args = [rc, blocks, data, sign, links, ca.DM(self.task_inputs)]
        lin = self._linear
        n_lin = lin.size1()

        def constraints(gk):  # mapped local g (neq + 2, M) -> the NLP's g
            return ca.vertcat(ca.vec(gk[:neq, :]), gk[neq, :].T, gk[neq + 1, :].T, lin @ x)
        g = constraints(self._local["g"].map(m, shared, [False])(*args))
        # the solvers' g: the same with the compiled keypoint g where there is one (the same
        # values); `_specs` keeps the virtual machine's (CasADi's own derivatives of it)
        g_kp = g if loc["g"] is self._local["g"] or not COMPILED_G else constraints(
            loc["g"].map(m, shared, [False])(*args))
        n_base = g.numel()
        loc_c = self.rowfns.compiled_rows(which, None) if self.rowfns.n_clearance else None
        clear = None if loc_c is None else mapped_block(loc_c, (rc, blocks), m, n_base,
                                                         self._columns)
        if clear is not None:
            g, g_kp = ca.vertcat(g, clear[0]), ca.vertcat(g_kp, clear[0])
        loc_p = self.rowfns.compiled_rows(None, planes) if nw else None
        plane_cols = partial(self._plane_columns, nw=nw)
        plane_args, plane_shared = None, [True, False, False, True]
        if nw:
            plane_args = (rc, blocks, w, loc_p["radii"])
        plane = None if not nw else mapped_block(loc_p, plane_args, m, g.numel(), plane_cols,
                                                  plane_shared)
        if plane is not None:
            g, g_kp = ca.vertcat(g, plane[0]), ca.vertcat(g_kp, plane[0])
        head = self._head
        f_map = loc["f"].map(m, shared, [True, False])
        fk, grad_k = f_map(*args)
        h0, gh0, hh0 = head(x[:nr])
        f = fk + h0
        grad = ca.densify(ca.vertcat(gh0 + ca.sum2(grad_k[:nr, :]), ca.sum2(grad_k[nr:nrc, :]),
                                     ca.vec(grad_k[nrc:, :]), ca.DM.zeros(m * nw)))
        grad_f = ca.Function("nlp_grad_f", [x_all, p], [f, grad], ["x", "p"],
                             ["f", "grad_f_x"])

        # Jacobian: every nonzero of the mapped local Jacobians has one place; g comes from
        # the same mapped call (nlp_jac_g returns both)
        g_k, jac_k = loc["jac"].map(m, shared, [False, False])(*args)
        jr, jc = triplet(loc["jac"].sparsity_out(1))
        lr, lc = triplet(lin.sparsity())
        rows = [self._rows(k)[jr] for k in range(m)] + [m * (neq + 2) + lr]
        cols = [self._columns(k)[jc] for k in range(m)] + [lc]
        values = ca.vertcat(nonzeros(jac_k), ca.DM(lin.nonzeros()))
        g_all = constraints(g_k)
        for block in (clear, plane):
            if block is not None:
                values = ca.vertcat(values, block[1])
                rows, cols = rows + [block[2]], cols + [block[3]]
                g_all = ca.vertcat(g_all, block[4])
        jac = scatter(values, np.concatenate(rows), np.concatenate(cols), g.numel(), nx_all)
        jac_g = ca.Function("nlp_jac_g", [x_all, p], [g_all, jac], ["x", "p"],
                            ["g", "jac_g_x"])

        s = self.task.solver
        opts = {"ipopt.max_iter": s.max_iter, "ipopt.tol": s.tol,
                "ipopt.constr_viol_tol": s.constr_viol_tol, "ipopt.print_level": 0,
                "ipopt.sb": "yes", "print_time": False, "show_eval_warnings": False,
                "calc_lam_p": False, "grad_f": grad_f, "jac_g": jac_g, **MUMPS_ORDER[self.dof],
                **COLD_IPOPT, **(ROWS_IPOPT if clear is not None or plane is not None else {}),
                "ipopt.hessian_approximation": ("exact" if self.exact_hessian
                                                else "limited-memory")}
        if self.exact_hessian:
            lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", g.numel())
            lam = ca.vertcat(ca.reshape(lam_g[:m * neq], neq, m), lam_g[m * neq:m * (neq + 1)].T,
                             lam_g[m * (neq + 1):m * (neq + 2)].T)
            hess_k = loc["hess"].map(m, shared + [False, True], [False])(*args, lam, lam_f)
            hr, hc = triplet(loc["hess"].sparsity_out(0))
            h0r, h0c = triplet(head.sparsity_out(2))
            rows = [self._columns(k)[hr] for k in range(m)] + [h0r]
            cols = [self._columns(k)[hc] for k in range(m)] + [h0c]
            values = ca.vertcat(nonzeros(hess_k), nonzeros(lam_f * hh0))
            n_clear = 0 if clear is None else clear[0].numel()
            if clear is not None:
                hv, hcr, hcc = mapped_hessian(loc_c, (rc, blocks), m,
                                              lam_g[n_base:n_base + n_clear], self._columns)
                values, rows, cols = ca.vertcat(values, hv), rows + [hcr], cols + [hcc]
            if plane is not None:
                hv, hcr, hcc = mapped_hessian(loc_p, plane_args, m, lam_g[n_base + n_clear:],
                                              plane_cols, plane_shared)
                values, rows, cols = ca.vertcat(values, hv), rows + [hcr], cols + [hcc]
            hess = scatter(values, np.concatenate(rows), np.concatenate(cols), nx_all, nx_all)
            opts["hess_lag"] = ca.Function("nlp_hess_l", [x_all, p, lam_f, lam_g], [hess],
                                           ["x", "p", "lam_f", "lam_g"],
                                           ["triu_hess_gamma_x_x"])
        half = self.half_range
        nc = 0 if loc_c is None else loc_c["g"].numel_out(0)
        nc += sum(pl.unit_rows(self.rowfns.plane_units[j]) for j in planes)
        plane = [] if self.plane is None else [self.plane.rhs / self.length_m]
        lbg = np.concatenate([np.zeros(m * neq),
                              np.full(m, 0.0 if self.dof is TaskDoF.GENERAL else -0.5),
                              np.full(m, self.mu_min), np.full(n * (m - 1), -BRANCH_STEP),
                              np.tile(-half, m), plane, np.zeros(m * nc)])
        ubg = np.concatenate([np.zeros(m * neq), np.full(2 * m, np.inf),
                              np.full(n * (m - 1), BRANCH_STEP), np.tile(half, m), plane,
                              np.full(m * nc, np.inf)])
        assert lbg.size == g.numel() == m * (neq + 2 + nc) + n_lin
        spec = {"x": x_all, "p": p, "f": f, "g": g}
        name = f"loop2_{self.structure.name}" + ("" if which is None else "_rows")
        key = (which, planes) if planes else which
        self._specs[key] = (spec, opts)
        if g_kp is not g:
            self._solver_g[key] = g_kp
        solver = self._nlpsol(name, key) if solver else None
        if not terms:
            return solver, None, lbg, ubg
        link_sym = ca.MX.sym("links", 2 * n)
        tau2, qd2, ci = loc["terms"].map(m, shared, [True, True, True])(
            rc, blocks, data, 1.0, link_sym, ca.DM(self.task_inputs))
        size = self._size(x[:nr])
        terms = ca.Function("terms", [x_all, link_sym], [
            tau2, size, qd2, ci / m, self._objective(tau2, size, qd2, ci)])
        return solver, terms, lbg, ubg

    @cached_property
    def _specs(self) -> dict:
        return {}

    @cached_property
    def _solver_g(self) -> dict:
        """Per key of `_specs` whose g has a compiled version: that g (`_nlpsol`)."""
        return {}

    def _nlpsol(self, name: str, key, extra: dict | None = None) -> ca.Function:
        """IPOPT on the NLP `_specs[key]` with its options and `extra`; its g is the one with
        the compiled keypoint g where there is one (`_solver_g`: IPOPT evaluates g at every
        line-search trial). nlpsol builds, but never evaluates, the gradient of the
        Lagrangian from that g (jac_g and hess_lag are given; hence the compiled g's finite
        differences, kinematics/kernels.py `STAND_IN`)."""
        spec, opts = self._specs[key]
        g = self._solver_g.get(key)
        return ca.nlpsol(name, "ipopt", spec if g is None else dict(spec, g=g),
                         dict(opts, **(extra or {})))

    @property
    def _spec(self):
        """(spec, opts) of `nlp`."""
        self.nlp  # noqa: B018
        return self._specs[None]

    def _warm(self, cols) -> ca.Function:
        (self.nlp if cols is None else self.nlp_free)  # noqa: B018
        suffix = "_warm" if cols is None or not self.rowfns.n_clearance else "_free_warm"
        return self._nlpsol(f"loop2_{self.structure.name}{suffix}",
                            cols if self.rowfns.n_clearance else None, WARM_IPOPT[self.dof])

    @cached_property
    def warm_solver(self) -> ca.Function:
        """The same NLP for starts at an earlier optimum: a small initial barrier parameter
        and bound push, so IPOPT does not first push the iterate into the interior. It shares
        the cold solver's derivative functions."""
        return self._warm(None)

    @cached_property
    def warm_solver_free(self) -> ca.Function:
        """`warm_solver` without the clearance rows."""
        return self._warm(()) if self.rowfns.n_clearance else self.warm_solver

    @property
    def chain_key(self) -> str:
        """Names the chain's compiled keypoint functions (the structure's name; the cache
        key itself is the functions' serialization)."""
        return self.structure.name

    @property
    def exact_hessian(self) -> bool:
        return self.task.solver.hessian is Hessian.EXACT

    # -- variable layout -----------------------------------------------------------------
    def split(self, x):
        """x -> per keypoint lists of q, qd, qdd, tau (unscaled)."""
        n, nr, t_ref = self.n, self.chain.n_rho, self.task.objective.effort_reference_nm
        qs, qds, qdds, taus = [], [], [], []
        for k in range(self.m):
            o = nr + n + self.nb * k
            qs.append(x[o:o + n])
            qds.append(self.v_ref * x[o + n:o + 2 * n])
            qdds.append(self.a_ref * x[o + 2 * n:o + 3 * n])
            taus.append(t_ref * x[o + 3 * n:o + 4 * n])
        return qs, qds, qdds, taus

    @cached_property
    def _tau_map(self) -> ca.Function:
        s = self.model.sym
        centre, links = ca.SX.sym("c", self.n), ca.SX.sym("links", 2 * self.n)
        tk = TaskInputs.of(ca.DM(self.task_inputs), self.n)
        delta = self._delta(s.rho, centre, links, tk)
        tau = self.model.invdyn(s.q, s.qd, s.qdd, s.rho, tk.gravity, delta)
        return ca.Function("tau", [s.q, s.qd, s.qdd, s.rho, centre, links], [tau]).map(
            self.m, [False] * 3 + [True] * 3, [False])

    @property
    def half_range(self) -> np.ndarray:
        """Half the usable travel of each joint (the task's range less the margins)."""
        return (1 - 2 * JOINT_MARGIN) * (self.q_hi - self.q_lo) / 2

    def pack(self, rho, centre, q, qd, qdd, links: NominalLinks) -> np.ndarray:
        """The NLP vector; the lifted torques are computed from the rest (with `links`)."""
        tau = np.asarray(self._tau_map(q.T, qd.T, qdd.T, rho, centre, links.vector(self.n))).T
        tau = np.where(np.isfinite(tau), tau, 0.0) / self.task.objective.effort_reference_nm
        blocks = np.concatenate([q, qd / self.v_ref, qdd / self.a_ref, tau], axis=1)
        return np.concatenate([rho, centre, blocks.ravel()])

    def unpack(self, x: np.ndarray):
        """x -> rho, window centres c, and q, qd, qdd at the keypoints."""
        n, nr = self.n, self.chain.n_rho
        blocks = np.asarray(x[nr + n:]).reshape(self.m, self.nb)
        return (np.asarray(x[:nr]), np.asarray(x[nr:nr + n]), blocks[:, :n],
                blocks[:, n:2 * n] * self.v_ref, blocks[:, 2 * n:3 * n] * self.a_ref)

    def x_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        wide = np.where(self.revolute, 3 * math.pi, 5.0)
        c_hi = np.where(self.revolute, math.pi, 2.0)
        block_lo = np.concatenate([-wide, np.full(self.nb - self.n, -np.inf)])
        block_hi = np.concatenate([wide, np.full(self.nb - self.n, np.inf)])
        return (np.concatenate([self.rho_lo, -c_hi, np.tile(block_lo, self.m)]),
                np.concatenate([self.rho_hi, c_hi, np.tile(block_hi, self.m)]))


@dataclass(frozen=True)
class TaskInputs:
    """The parts of the keypoint functions' `task` input (`Loop2Problem.task_inputs`):
    characteristic length, velocity and acceleration references, torque reference, gravity,
    payload mass, centre of mass and inertia (xx xy xz yy yz zz), the heading axis (2T1R and
    3T1R), the joint ranges' mid points, the objective's weights (effort, joint velocity,
    condition) and M n and M (keypoints times joints, keypoints)."""

    length: object
    v_ref: object
    a_ref: object
    t_ref: object
    gravity: object
    mass: object
    com: object
    inertia: object  # 3 x 3
    heading: object
    q_mid: object
    w_effort: object
    w_velocity: object
    w_condition: object
    mn: object
    m: object

    @staticmethod
    def size(n: int) -> int:
        return 25 + n

    @classmethod
    def of(cls, v, n: int) -> "TaskInputs":
        i6 = v[11:17]
        inertia = ca.vertcat(ca.horzcat(i6[0], i6[1], i6[2]), ca.horzcat(i6[1], i6[3], i6[4]),
                             ca.horzcat(i6[2], i6[4], i6[5]))
        return cls(v[0], v[1], v[2], v[3], v[4:7], v[7], v[8:11], inertia, v[17:20],
                   v[20:20 + n], v[20 + n], v[21 + n], v[22 + n], v[23 + n], v[24 + n])
