"""The loop-2 NLP of one structure and task: built once in SX, solved from many starts.

Decision variables: rho (link parameters and base placement), and at each of the M keypoints
q, qd / v_ref, qdd / a_ref (lifted velocities and accelerations). Constraints per keypoint:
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
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from ..chain import Placement, is_joint_marker
from ..dof import TaskDoF
from ..errors import ConfigError
from ..structures import Structure
from ..symbolic import build_model
from ..task.schema import Hessian, Task
from ..task.trajectory import Trajectory
from .nominal import NominalLinks, nominal_delta

CONDITION_MARGIN = 0.8  # the NLP bounds the condition number by this fraction of the limit
JOINT_MARGIN = 0.01  # the NLP keeps q this fraction of the range inside the limits
BRANCH_STEP = 0.1  # rad or m: Hermite step defect between consecutive keypoints
LENGTH_KEYS = ("a", "b", "d")
SIZE_SMOOTHING_M = 0.01  # |l| ~ sqrt(l^2 + eps^2) in the size term (a sharper kink stalls IPOPT)
# IPOPT from an earlier optimum (benchmarks/loop2.py --rounds: 7-16 instead of 13-150 iterations)
WARM_IPOPT = {"ipopt.mu_init": 1e-4, "ipopt.bound_push": 1e-6, "ipopt.bound_frac": 1e-6}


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
        tx, ty, tz = task.tool_offset_m
        self.chain = structure.chain(base=base, ee=Placement(x=tx, y=ty, z=tz))
        self.model = build_model(self.chain)
        self.n = self.chain.n
        self.dof: TaskDoF = task.dof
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
        ts = traj.twist[:, self.rows] * self.row_scale
        tr = traj.twist_rate[:, self.rows] * self.row_scale
        self.v_ref = max(float(np.abs(ts).max()), 1e-2)
        self.a_ref = max(float(np.abs(tr).max()), 1e-2)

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
    def jdq(self) -> ca.Function:
        return self.model.jdot_qd

    @cached_property
    def heading_axis(self) -> np.ndarray:
        """2T1R/3T1R: a unit vector fixed in the end-effector frame that stays horizontal (the
        world vertical is constant in that frame for these structures); its angle about z is
        the yaw compared with the task's. The frame's x axis when it is horizontal."""
        rho = (self.rho_lo + self.rho_hi) / 2
        _, r9, _ = self.kin(np.zeros(self.n), rho)
        up = np.asarray(r9).reshape(3, 3, order="F").T @ np.array([0.0, 0.0, 1.0])
        for axis in np.eye(3):
            h = axis - (axis @ up) * up
            if np.linalg.norm(h) > 0.5:
                return h / np.linalg.norm(h)
        raise AssertionError("unreachable: two unit axes cannot both be near vertical")

    # -- NLP -----------------------------------------------------------------------------
    def _keypoint_terms(self, q, qd, qdd, rho, sign, k, delta):
        kp, rows, nt = self.kp, self.rows, self.n_trans
        p, r9, jac = self.kin(q, rho)
        rot = ca.reshape(r9, 3, 3)
        rd = ca.DM(kp.rotation[k])
        eq = [(p - ca.DM(kp.position_m[k]))[:nt] / self.length_m]
        if self.dof is TaskDoF.GENERAL:
            re = rd.T @ rot
            tr = re[0, 0] + re[1, 1] + re[2, 2]
            eq.append(ca.vertcat(re[2, 1] - re[1, 2], re[0, 2] - re[2, 0],
                                 re[1, 0] - re[0, 1]) / (1 + tr))
            ori = tr  # >= 0
        else:
            x, xd = rot @ ca.DM(self.heading_axis), rd[:, 0]
            c = ca.dot(x, xd)
            eq.append((xd[0] * x[1] - xd[1] * x[0]) / (1 + c))
            ori = c  # >= -1/2
        js = ca.diag(ca.DM(self.row_scale)) @ jac[rows, :]
        jdqd = self.jdq(q, qd, rho)[rows]
        scale = ca.DM(self.row_scale)
        eq.append((js @ qd - scale * ca.DM(kp.twist[k, rows])) / self.v_ref)
        eq.append((js @ qdd + scale * jdqd - scale * ca.DM(kp.twist_rate[k, rows]))
                  / self.a_ref)
        n = self.n
        fro2 = ca.sumsqr(js) / n
        det = ca.det(js)
        mu = sign * det / fro2 ** (n / 2)
        cond_index = fro2 / (det**2) ** (1.0 / n)
        tau = self.model.invdyn(q, qd, qdd, rho, ca.DM(self.task.gravity_m_s2), delta)
        return ca.vertcat(*eq), ori, mu, tau, cond_index

    def parameters(self, links: NominalLinks, sign: int) -> np.ndarray:
        """The NLP's p: the determinant sign, then the nominal link model."""
        return np.concatenate([[float(sign)], links.vector(self.n)])

    def _delta(self, rho, centre, links):
        pay = self.task.payload
        return nominal_delta(self.chain, rho, pay.mass_kg, pay.com_m, pay.inertia_kgm2, links,
                             travel_shift=centre - ca.DM((self.q_lo + self.q_hi) / 2))

    @cached_property
    def nlp(self):
        """(solver, objective-terms function (x, links) -> effort, size, velocity, cond,
        total; lbg, ubg) built once; solver p = `parameters(links, sign)`."""
        n, m, nr = self.n, self.m, self.chain.n_rho
        x = ca.SX.sym("x", nr + n + 4 * n * m)
        sign = ca.SX.sym("sign")
        links = ca.SX.sym("links", 2 * n)
        rho, centre = x[:nr], x[nr:nr + n]
        delta = self._delta(rho, centre, links)
        qs, qds, qdds, taus = self.split(x)
        eqs, oris, mus, steps, windows = [], [], [], [], []
        effort = velocity = cond = lifted = 0
        w = self.task.objective
        for k in range(m):
            e, ori, mu, tau, ci = self._keypoint_terms(qs[k], qds[k], qdds[k], rho, sign, k,
                                                       delta)
            # lifted torques: the Hessian of sum tau^2 through tau(q, ...) is twice as large
            eqs.append(ca.vertcat(e, (taus[k] - tau) / w.effort_reference_nm))
            tau2, qd2 = ca.sumsqr(tau), ca.sumsqr(qds[k])
            lifted += ca.sumsqr(taus[k])
            windows.append(qs[k] - centre)
            oris.append(ori)
            mus.append(mu)
            effort, velocity, cond = effort + tau2, velocity + qd2, cond + ci
            if k:
                dt = float(self.kp.t_s[k] - self.kp.t_s[k - 1])
                steps.append(qs[k] - qs[k - 1] - dt / 2 * (qds[k - 1] + qds[k])
                             - dt**2 / 12 * (qdds[k - 1] - qdds[k]))
        size = sum(ca.sqrt(rho[self.chain.params.index(p)] ** 2 + SIZE_SMOOTHING_M**2)
                   for p in self.length_params) if self.length_params else ca.SX(0)

        def objective(effort, cond):
            total = w.size * size / self.length_m
            if w.effort:
                total += w.effort * effort / (m * n * w.effort_reference_nm**2)
            if w.joint_velocity:
                total += w.joint_velocity * velocity / (m * n)
            if w.condition:
                total += w.condition * (cond / m - 1.0)
            return total
        total = objective(lifted, cond)
        g = ca.vertcat(*eqs, *oris, *mus, *steps, *windows)
        n_eq = sum(e.numel() for e in eqs)
        ori_lo = 0.0 if self.dof is TaskDoF.GENERAL else -0.5
        half = self.half_range
        lbg = np.concatenate([np.zeros(n_eq), np.full(m, ori_lo), np.full(m, self.mu_min),
                              np.full(n * (m - 1), -BRANCH_STEP), np.tile(-half, m)])
        ubg = np.concatenate([np.zeros(n_eq), np.full(2 * m, np.inf),
                              np.full(n * (m - 1), BRANCH_STEP), np.tile(half, m)])
        s = self.task.solver
        opts = {"ipopt.max_iter": s.max_iter, "ipopt.tol": s.tol,
                "ipopt.constr_viol_tol": s.constr_viol_tol, "ipopt.print_level": 0,
                "ipopt.sb": "yes", "print_time": False, "show_eval_warnings": False,
                "ipopt.hessian_approximation": ("exact" if self.exact_hessian
                                                else "limited-memory")}
        spec = {"x": x, "p": ca.vertcat(sign, links), "f": total, "g": g}
        solver = ca.nlpsol(f"loop2_{self.structure.name}", "ipopt", spec, opts)
        self._spec = (spec, opts)
        terms = ca.Function("terms", [x, links], [effort, size, velocity, cond / m,
                                                  objective(effort, cond)])
        return solver, terms, lbg, ubg

    @cached_property
    def warm_solver(self) -> ca.Function:
        """The same NLP for starts at an earlier optimum: a small initial barrier parameter
        and bound push, so IPOPT does not first push the iterate into the interior. It shares
        the cold solver's derivative functions (0.1 s instead of a second Hessian build)."""
        solver = self.nlp[0]
        spec, opts = self._spec
        opts = dict(opts, **WARM_IPOPT, grad_f=solver.get_function("nlp_grad_f"),
                    jac_g=solver.get_function("nlp_jac_g"))
        if self.exact_hessian:
            opts["hess_lag"] = solver.get_function("nlp_hess_l")
        return ca.nlpsol(f"loop2_{self.structure.name}_warm", "ipopt", spec, opts)

    @property
    def exact_hessian(self) -> bool:
        return self.task.solver.hessian is Hessian.EXACT

    # -- variable layout -----------------------------------------------------------------
    def split(self, x):
        """x -> per keypoint lists of q, qd, qdd, tau (unscaled)."""
        n, nr, t_ref = self.n, self.chain.n_rho, self.task.objective.effort_reference_nm
        qs, qds, qdds, taus = [], [], [], []
        for k in range(self.m):
            o = nr + n + 4 * n * k
            qs.append(x[o:o + n])
            qds.append(self.v_ref * x[o + n:o + 2 * n])
            qdds.append(self.a_ref * x[o + 2 * n:o + 3 * n])
            taus.append(t_ref * x[o + 3 * n:o + 4 * n])
        return qs, qds, qdds, taus

    @cached_property
    def _tau_map(self) -> ca.Function:
        s = self.model.sym
        centre, links = ca.SX.sym("c", self.n), ca.SX.sym("links", 2 * self.n)
        delta = self._delta(s.rho, centre, links)
        tau = self.model.invdyn(s.q, s.qd, s.qdd, s.rho, ca.DM(self.task.gravity_m_s2), delta)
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
        blocks = np.asarray(x[nr + n:]).reshape(self.m, 4 * n)
        return (np.asarray(x[:nr]), np.asarray(x[nr:nr + n]), blocks[:, :n],
                blocks[:, n:2 * n] * self.v_ref, blocks[:, 2 * n:3 * n] * self.a_ref)

    def x_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        wide = np.where(self.revolute, 3 * math.pi, 5.0)
        c_hi = np.where(self.revolute, math.pi, 2.0)
        block_lo = np.concatenate([-wide, np.full(3 * self.n, -np.inf)])
        block_hi = np.concatenate([wide, np.full(3 * self.n, np.inf)])
        return (np.concatenate([self.rho_lo, -c_hi, np.tile(block_lo, self.m)]),
                np.concatenate([self.rho_hi, c_hi, np.tile(block_hi, self.m)]))
