"""Batched numeric kinematics, Newton inverse kinematics, and the check along all samples.

All evaluations go through `kin.map(P)` (one CasADi call for P configurations); the Newton
steps are batched numpy solves of the square task Jacobian (translational rows / L).
"""

from __future__ import annotations

import threading

import casadi as ca
import numpy as np

from ..dof import TaskDoF
from .result import TrajectoryCheck

POSE_TOLERANCE = 1e-8  # m and rad, along the whole trajectory
MAX_STEP = 0.3  # largest Newton step per joint (rad or m)
IK_MEMO = 8  # trajectory_ik results kept per BatchKinematics (a structure has 8 starts)


class BatchKinematics:
    """p (P, 3), R (P, 3, 3), J (P, 6, n) and Jd qd (P, 6) of a Loop2Problem for P configs.

    One mapped CasADi call per batch, numpy arrays bound by pointer (`Function.buffer()`), no
    DM conversion: C-ordered (P, k) arrays are CasADi's k x P blocks. The functions have dense
    outputs (the buffer receives nonzeros). They stay in CasADi's virtual machine: compiled at
    -O1 they took half the time per call, but loop 2's CPU did not move measurably (the
    Newton steps' numpy work dominates; docs/performance.md "Loop 2 of the small chains")."""

    def __init__(self, problem):
        self.problem = problem
        self.n = problem.n
        self._buffers: dict[tuple[str, int], tuple] = {}
        self._ik_memo: dict[bytes, tuple] = {}  # trajectory_ik's last results
        self._lock = threading.Lock()  # a buffer holds its argument pointers: one call at a time
        s = problem.model.sym
        kin = problem.kin(s.q, s.rho)
        self._f = {"kin": ca.Function("kin_dense", [s.q, s.rho], [ca.densify(v) for v in kin]),
                   "jdq": ca.Function("jdq_dense", [s.q, s.qd, s.rho],
                                      [ca.densify(problem.jdq(s.q, s.qd, s.rho))])}

    def _call(self, name: str, args: list[np.ndarray], outs: list[np.ndarray]) -> None:
        key = (name, args[0].shape[0])
        args = [np.ascontiguousarray(a, dtype=np.float64) for a in args]
        with self._lock:
            if key not in self._buffers:
                self._buffers[key] = self._f[name].map(key[1]).buffer()
            buf, trigger = self._buffers[key]
            for i, a in enumerate(args):
                buf.set_arg(i, memoryview(a))
            for i, o in enumerate(outs):
                buf.set_res(i, memoryview(o))
            trigger()

    @staticmethod
    def _rho(rho: np.ndarray, count: int) -> np.ndarray:
        rho = np.asarray(rho, dtype=np.float64)
        return np.broadcast_to(rho, (count, rho.size)) if rho.ndim == 1 else rho

    def pose_jacobian(self, q: np.ndarray, rho: np.ndarray):
        count = q.shape[0]
        p, r9, jac = np.empty((count, 3)), np.empty((count, 9)), np.empty((count, self.n, 6))
        self._call("kin", [q, self._rho(rho, count)], [p, r9, jac])
        # each sample's R and J are column-major: C-ordered they are R^T and J^T
        return p, r9.reshape(count, 3, 3).transpose(0, 2, 1), jac.transpose(0, 2, 1)

    def jdot_qd(self, q: np.ndarray, qd: np.ndarray, rho: np.ndarray) -> np.ndarray:
        count = q.shape[0]
        out = np.empty((count, 6))
        self._call("jdq", [q, qd, self._rho(rho, count)], [out])
        return out


def task_error(problem, p, rot, p_des, rot_des) -> np.ndarray:
    """(P, n): desired minus actual in the task rows, translational rows / L, rotation as a
    world-frame rotation vector (3T3R) or the heading angle about z (2T1R, 3T1R: the
    end-effector's horizontal `heading_axis` against the desired x axis)."""
    nt = problem.n_trans
    if problem.dof is not TaskDoF.GENERAL:  # written into one array (no stacking)
        e = np.empty((p.shape[0], nt + 1))
        np.divide((p_des - p)[:, :nt], problem.length_m, out=e[:, :nt])
        x, xd = rot @ problem.heading_axis, rot_des[:, :, 0]
        # arctan2 into a contiguous array, as before (its vectorized loop may be another
        # one for strided output)
        e[:, nt] = np.arctan2(x[:, 0] * xd[:, 1] - x[:, 1] * xd[:, 0],
                              np.einsum("ij,ij->i", x, xd))
        return e
    e_p = (p_des - p)[:, :nt] / problem.length_m  # 3T3R: the rotation vector
    r_err = rot_des @ rot.transpose(0, 2, 1)
    w = np.stack([r_err[:, 2, 1] - r_err[:, 1, 2], r_err[:, 0, 2] - r_err[:, 2, 0],
                  r_err[:, 1, 0] - r_err[:, 0, 1]], axis=1) / 2
    s = np.linalg.norm(w, axis=1)
    c = (np.trace(r_err, axis1=1, axis2=2) - 1) / 2
    angle = np.arctan2(s, c)
    factor = np.where(s > 1e-12, angle / np.maximum(s, 1e-300), 1.0)
    return np.hstack([e_p, w * factor[:, None]])


def pose_errors(problem, p, rot, p_des, rot_des) -> tuple[np.ndarray, np.ndarray]:
    """Per sample: position error (m, task rows) and orientation error angle (rad)."""
    e = task_error(problem, p, rot, p_des, rot_des)
    nt = problem.n_trans
    return (np.linalg.norm(e[:, :nt], axis=1) * problem.length_m,
            np.linalg.norm(e[:, nt:], axis=1))


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Batched a^-1 b for (P, n, n) and (P, n); the pseudo-inverse where a is singular, NaN
    where a or b is not finite."""
    # the rows' checks only when something is not finite (they cost more than the solve)
    any_bad = not (np.isfinite(a).all() and np.isfinite(b).all())
    if any_bad:
        bad = ~(np.isfinite(a).all(axis=(1, 2)) & np.isfinite(b).all(axis=1))
        a = np.where(bad[:, None, None], np.eye(a.shape[1]), a)
        b = np.where(bad[:, None], 0.0, b)
    try:
        x = np.linalg.solve(a, b[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:  # some a is exactly singular: the pseudo-inverse for those
        singular = np.linalg.det(a) == 0  # the same LU as solve's (a zero pivot)
        x = np.empty_like(b)
        try:
            x[~singular] = np.linalg.solve(a[~singular], b[~singular][:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:
            singular[:] = True
        x[singular] = np.einsum("kij,kj->ki", np.linalg.pinv(a[singular]), b[singular])
    return np.where(bad[:, None], np.nan, x) if any_bad else x


def _row_max(a: np.ndarray) -> np.ndarray:
    """a.max(axis=1) of a (P, k) array, column by column (the same values: a maximum is
    exact, NaN wins in both; numpy's reduction over short rows is slow)."""
    out = a[:, 0].copy()
    for j in range(1, a.shape[1]):
        np.maximum(out, a[:, j], out=out)
    return out


def task_jacobian(problem, jac: np.ndarray) -> np.ndarray:
    return jac[:, problem.rows, :] * problem.row_scale[None, :, None]


def newton(problem, kin: BatchKinematics, q0, rho, p_des, rot_des, iterations: int,
           tol: float = 1e-14, jacobian: bool = False):
    """Damped Newton steps for all configurations at once -> (q, max |scaled error|), and
    with `jacobian` the pose Jacobian at q (`BatchKinematics.pose_jacobian`'s third, for
    `rates`). When the steps stop at the root the last step's evaluation at q is the answer
    (the same call on the same q): it is not made again."""
    q = np.array(q0, dtype=float)
    eye = np.eye(problem.n)
    rho = np.ascontiguousarray(kin._rho(rho, q.shape[0]))  # once, not per step
    done, jac = False, None
    with np.errstate(all="ignore"):  # diverging samples become NaN and are rejected
        for _ in range(iterations):
            q, err, done, jac = _newton_step(problem, kin, q, rho, p_des, rot_des, eye, tol)
            if done:
                break
        if not done:
            p, rot, jac = kin.pose_jacobian(q, rho)
            err = _row_max(np.abs(task_error(problem, p, rot, p_des, rot_des)))
    err = np.where(np.isfinite(err), err, np.inf)
    return (q, err, jac) if jacobian else (q, err)


def _newton_step(problem, kin, q, rho, p_des, rot_des, eye, tol):
    """One Levenberg-Marquardt step (damping -> 0 at the root: quadratic convergence);
    -> (q, max |scaled error| at the q given, done: no step taken, the pose Jacobian there)."""
    p, rot, jac = kin.pose_jacobian(q, rho)
    e = task_error(problem, p, rot, p_des, rot_des)
    err = _row_max(np.abs(e))
    active = err > tol
    if not active.any():
        return q, err, True, jac
    js = task_jacobian(problem, jac)
    if not np.isfinite(e).all():
        e = np.where(np.isfinite(e), e, 0.0)
    damping = 1e-2 * np.einsum("ki,ki->k", e, e) + 1e-12
    jjt = js @ js.transpose(0, 2, 1) + damping[:, None, None] * eye
    dq = np.einsum("kji,kj->ki", js, solve(jjt, e))
    if not np.isfinite(dq).all():
        dq = np.where(np.isfinite(dq), dq, 0.0)
    big = _row_max(np.abs(dq))[:, None]
    dq *= np.minimum(1.0, MAX_STEP / np.maximum(big, 1e-300))
    return np.where(active[:, None], q + dq, q), err, False, None  # q[active] += dq[active]


def rates(problem, kin: BatchKinematics, q, rho, twist, twist_rate, jac=None):
    """qd = J^-1 xd, qdd = J^-1 (xdd - Jd qd) in the task rows; also the scaled Jacobians.
    `jac`: the pose Jacobian at (q, rho) when the caller has it (`newton(jacobian=True)`)."""
    if jac is None:
        _, _, jac = kin.pose_jacobian(q, rho)
    js = task_jacobian(problem, jac)
    scale = problem.row_scale
    qd = solve(js, twist[:, problem.rows] * scale)
    jdqd = kin.jdot_qd(q, qd, rho)[:, problem.rows] * scale
    qdd = solve(js, twist_rate[:, problem.rows] * scale - jdqd)
    return qd, qdd, js


def trajectory_ik(problem, kin: BatchKinematics, rho, kq, kqd, kqdd):
    """q, qd, qdd, js on all samples, from second-order predictions at the nearest keypoint;
    samples that do not converge are redone by continuation from the previous sample. The
    last few results are kept (per `kin`): the active set's check of a start's optimum
    (`trajectory_q`) and the candidate made from it ask for the same one; a hit returns
    copies, and where the check kept q alone the rates follow from its q and Jacobian (what
    `_trajectory_ik` does after the same steps)."""
    key, entry = _memo_get(problem, kin, (rho, kq, kqd, kqdd))
    if entry is None:
        out = _trajectory_ik(problem, kin, rho, kq, kqd, kqdd)
        _memo_put(problem, kin, key, [None, None, tuple(a.copy() for a in out)])
        return out
    if entry[2] is None:  # q alone (`trajectory_q`): its rates, as `_trajectory_ik`'s
        traj = problem.traj
        q = entry[0]
        qd, qdd, js = rates(problem, kin, q, rho, traj.twist, traj.twist_rate, entry[1])
        entry[:] = [None, None, (q, qd, qdd, js)]
    return tuple(a.copy() for a in entry[2])


def trajectory_q(problem, kin: BatchKinematics, rho, kq, kqd, kqdd) -> np.ndarray:
    """`trajectory_ik`'s q alone (the same one, and kept for it: its rates are computed
    only when `trajectory_ik` asks for them)."""
    key, entry = _memo_get(problem, kin, (rho, kq, kqd, kqdd))
    if entry is None:
        q, jac = _trajectory_q(problem, kin, rho, kq, kqd, kqdd)
        _memo_put(problem, kin, key, [q.copy(), jac, None])
        return q
    return (entry[0] if entry[2] is None else entry[2][0]).copy()


def _memo_get(problem, kin, args):
    arrays = [np.asarray(a, dtype=np.float64) for a in args]
    key = b"".join(repr(a.shape).encode() + a.tobytes() for a in arrays)
    with kin._lock:
        hit = kin._ik_memo.get(key)
    return key, (hit[1] if hit is not None and hit[0] is problem else None)


def _memo_put(problem, kin, key, entry) -> None:
    with kin._lock:
        if len(kin._ik_memo) >= IK_MEMO:
            kin._ik_memo.pop(next(iter(kin._ik_memo)))
        kin._ik_memo[key] = (problem, entry)


def _trajectory_ik(problem, kin: BatchKinematics, rho, kq, kqd, kqdd):
    q, jac = _trajectory_q(problem, kin, rho, kq, kqd, kqdd)
    qd, qdd, js = rates(problem, kin, q, rho, problem.traj.twist, problem.traj.twist_rate, jac)
    return q, qd, qdd, js


def _trajectory_q(problem, kin: BatchKinematics, rho, kq, kqd, kqdd):
    """q on all samples and the pose Jacobian there (None where a sample was redone)."""
    traj, kp = problem.traj, problem.kp
    nearest = np.abs(traj.t_s[:, None] - kp.t_s[None, :]).argmin(axis=1)
    dt = (traj.t_s - kp.t_s[nearest])[:, None]
    q0 = kq[nearest] + kqd[nearest] * dt + 0.5 * kqdd[nearest] * dt**2
    q, err, jac = newton(problem, kin, q0, rho, traj.position_m, traj.rotation, 12,
                         jacobian=True)
    for i in np.nonzero(err > 1e-12)[0]:
        if i == 0:
            continue
        qi, ei = newton(problem, kin, q[i - 1:i], rho, traj.position_m[i:i + 1],
                        traj.rotation[i:i + 1], 30)
        if ei[0] < err[i]:
            q[i], err[i], jac = qi[0], ei[0], None  # q moved: rates evaluates it again
    return q, jac


def check_trajectory(problem, kin: BatchKinematics, rho, q, qd, js, sign: int,
                     shift=None) -> TrajectoryCheck:
    """q in the candidate's chain, i.e. the problem's joint coordinates minus `shift`."""
    traj = problem.traj
    shift = np.zeros(problem.n) if shift is None else shift
    p, rot, _ = kin.pose_jacobian(q + shift, rho)
    e_pos, e_rot = pose_errors(problem, p, rot, traj.position_m, traj.rotation)
    if problem.dof is TaskDoF.PLANAR:  # z is no task row: the tool point on the plane too
        e_pos = np.hypot(e_pos, p[:, 2] - traj.position_m[:, 2])
    sv = np.linalg.svd(js, compute_uv=False)
    cond = sv[:, 0] / np.maximum(sv[:, -1], 1e-300)
    margin = np.minimum(q - problem.q_lo, problem.q_hi - q).min()
    signs = np.sign(np.linalg.det(js))
    dt = np.diff(traj.t_s)[:, None]
    qdd_max = np.abs(np.gradient(qd, traj.t_s, axis=0)).max(axis=0)
    jump = (np.abs(np.diff(q, axis=0)) - 2.0 * np.maximum(np.abs(qd[1:]), np.abs(qd[:-1])) * dt
            - qdd_max * dt**2)
    reason = ""
    if not np.all(np.isfinite(q)) or max(e_pos.max(), e_rot.max()) > POSE_TOLERANCE:
        worst = int(np.argmax(np.maximum(e_pos, e_rot)))
        reason = (f"inverse kinematics fails at t = {traj.t_s[worst]:.3f} s (pose error "
                  f"{max(e_pos[worst], e_rot[worst]):.2e})")
    elif margin < -1e-12:
        reason = f"joint limit exceeded by {-margin:.3g} between keypoints"
    elif np.any(signs != sign):
        reason = "the trajectory crosses a singularity (det J changes sign)"
    elif cond.max() > problem.task.conditioning.max_condition:
        reason = (f"condition number {cond.max():.1f} above "
                  f"{problem.task.conditioning.max_condition:g} between keypoints")
    elif jump.max() > 1e-6:
        reason = "the joint trajectory jumps between inverse-kinematics branches"
    clearances = (problem.rowfns.clearances(q + shift, rho) if problem.rowfns.checks_clearance
                  else None)
    worst = clearances.worst() if clearances is not None else None
    safety = problem.environment.safety_distance_m
    if not reason and worst is not None and worst[2] < problem.environment.check_bound_m:
        (body, other), k, value = worst
        what = "penetrates" if value < 0 else "comes within"
        reason = (f"{body} {what} {other} at t = {traj.t_s[k]:.3f} s (clearance "
                  f"{value * 1000:.1f} mm, safety distance {safety * 1000:.1f} mm)")
    return TrajectoryCheck(float(e_pos.max()), float(e_rot.max()), float(cond.max()),
                           float(margin), not reason, reason, clearances)
