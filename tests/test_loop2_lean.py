"""Loop 2's work outside IPOPT against the code it replaced (main b185a20), bit for bit: the
Newton step's arithmetic written with fewer numpy calls (`ik._newton_step`, `ik.task_error`,
`ik.solve`), the screening's pruning at every keypoint (`starts._batch`), and the
full-trajectory q of the active set's check with its rates computed only for a candidate
(`ik.trajectory_q`, `ik.trajectory_ik`). The old code is copied here."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from synth_cli.bodies import BodySettings
from synth_cli.dof import TaskDoF
from synth_cli.kinematics import examples, ik
from synth_cli.kinematics import starts as S
from synth_cli.kinematics.problems import cached_problem
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"


# -- b185a20's code ------------------------------------------------------------------------
def _old_task_error(problem, p, rot, p_des, rot_des):
    nt = problem.n_trans
    e_p = (p_des - p)[:, :nt] / problem.length_m
    if problem.dof is TaskDoF.GENERAL:
        r_err = rot_des @ rot.transpose(0, 2, 1)
        w = np.stack([r_err[:, 2, 1] - r_err[:, 1, 2], r_err[:, 0, 2] - r_err[:, 2, 0],
                      r_err[:, 1, 0] - r_err[:, 0, 1]], axis=1) / 2
        s = np.linalg.norm(w, axis=1)
        c = (np.trace(r_err, axis1=1, axis2=2) - 1) / 2
        angle = np.arctan2(s, c)
        factor = np.where(s > 1e-12, angle / np.maximum(s, 1e-300), 1.0)
        e_r = w * factor[:, None]
    else:
        x, xd = rot @ problem.heading_axis, rot_des[:, :, 0]
        e_r = np.arctan2(x[:, 0] * xd[:, 1] - x[:, 1] * xd[:, 0],
                         np.einsum("ij,ij->i", x, xd))[:, None]
    return np.hstack([e_p, e_r])


def _old_solve(a, b):
    bad = ~(np.isfinite(a).all(axis=(1, 2)) & np.isfinite(b).all(axis=1))
    if bad.any():
        a = np.where(bad[:, None, None], np.eye(a.shape[1]), a)
        b = np.where(bad[:, None], 0.0, b)
    try:
        x = np.linalg.solve(a, b[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:
        singular = np.linalg.det(a) == 0
        x = np.empty_like(b)
        try:
            x[~singular] = np.linalg.solve(a[~singular], b[~singular][:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:
            singular[:] = True
        x[singular] = np.einsum("kij,kj->ki", np.linalg.pinv(a[singular]), b[singular])
    return np.where(bad[:, None], np.nan, x)


def _old_step(problem, kin, q, rho, p_des, rot_des, eye, tol):
    p, rot, jac = kin.pose_jacobian(q, rho)
    e = _old_task_error(problem, p, rot, p_des, rot_des)
    err = np.abs(e).max(axis=1)
    active = err > tol
    if not active.any():
        return q, err, True, jac
    js = ik.task_jacobian(problem, jac)
    e = np.where(np.isfinite(e), e, 0.0)
    damping = 1e-2 * np.einsum("ki,ki->k", e, e) + 1e-12
    jjt = js @ js.transpose(0, 2, 1) + damping[:, None, None] * eye
    dq = np.einsum("kji,kj->ki", js, _old_solve(jjt, e))
    dq = np.where(np.isfinite(dq), dq, 0.0)
    big = np.abs(dq).max(axis=1, keepdims=True)
    dq *= np.minimum(1.0, ik.MAX_STEP / np.maximum(big, 1e-300))
    q = q.copy()
    q[active] += dq[active]
    return q, err, False, None


def _old_newton(problem, kin, q0, rho, p_des, rot_des, iterations, tol=1e-14):
    q = np.array(q0, dtype=float)
    eye = np.eye(problem.n)
    done, jac = False, None
    for _ in range(iterations):
        with np.errstate(all="ignore"):
            q, err, done, jac = _old_step(problem, kin, q, rho, p_des, rot_des, eye, tol)
        if done:
            break
    if not done:
        with np.errstate(all="ignore"):
            p, rot, jac = kin.pose_jacobian(q, rho)
            err = np.abs(_old_task_error(problem, p, rot, p_des, rot_des)).max(axis=1)
    return q, np.where(np.isfinite(err), err, np.inf), jac


def _old_batch(problem, kin, rho, q, prune=False):
    """b185a20's `starts._batch`: pruned after the first keypoint only."""
    kp, m, n = problem.kp, problem.m, problem.n
    count = rho.shape[0]
    qs, qds, qdds, errs, dets, mus = [], [], [], [], [], []
    qd = qdd = None
    keep = np.arange(count)
    for k in range(m):
        size = keep.size
        pd = np.tile(kp.position_m[k], (size, 1))
        rd = np.tile(kp.rotation[k], (size, 1, 1))
        if k:
            dt = kp.t_s[k] - kp.t_s[k - 1]
            q = q + qd * dt + 0.5 * qdd * dt**2
        q, err, jac = ik.newton(problem, kin, q, rho[keep], pd, rd, 40 if k == 0 else 8,
                                tol=1e-12, jacobian=True)
        with np.errstate(all="ignore"):
            qd, qdd, js = ik.rates(problem, kin, q, rho[keep],
                                   np.tile(kp.twist[k], (size, 1)),
                                   np.tile(kp.twist_rate[k], (size, 1)), jac)
            det = np.linalg.det(js)
            mu = np.abs(det) / np.maximum((js**2).sum(axis=(1, 2)) / n, 1e-300) ** (n / 2)
        bad = ~np.isfinite(qd).all(axis=1) | ~np.isfinite(qdd).all(axis=1)
        qd, qdd = np.where(bad[:, None], 0.0, qd), np.where(bad[:, None], 0.0, qdd)
        err = np.where(bad, np.inf, err)
        if k == 0 and prune:
            alive = err <= 1e-8
            if alive.any() and problem.rowfns.checks_clearance:
                alive[alive] = S._collision(problem, rho[alive], q[alive][:, None]) == 0
            first = (q, qd, qdd, err, det, mu)
            keep = np.flatnonzero(alive)
            q, qd, qdd, err, det, mu = (v[keep] for v in first)
        qs.append(q)
        qds.append(qd)
        qdds.append(qdd)
        errs.append(err)
        dets.append(det)
        mus.append(mu)
        if not keep.size:
            break
    if keep.size < count:
        for rows, v0, fill in zip((qs, qds, qdds, errs, dets, mus), first,
                                  (None, None, None, np.inf, None, None)):
            out = np.repeat(v0[:, None], m, axis=1)
            if fill is not None:
                out[:, 1:] = fill
            if keep.size and m > 1:
                out[keep, 1:] = np.stack(rows[1:], axis=1)
            rows[:] = [out[:, j] for j in range(m)]
    q_all, centre = S._wrap(problem, np.stack(qs, axis=1))
    qd_all, qdd_all = np.stack(qds, axis=1), np.stack(qdds, axis=1)
    err, det, mu = np.stack(errs, 1), np.stack(dets, 1), np.stack(mus, 1)
    return rho, centre, q_all, qd_all, qdd_all, err, det, mu


# -- fixtures --------------------------------------------------------------------------------
def _problem(name):
    task = load_task(TASKS / f"{name}.yaml")
    structure = {"planar_pick_place": examples.planar_rrr,
                 "scara_pick_place": examples.scara_rrpr,
                 "handling_3t3r": examples.industrial_6r}[name]()
    problem, kin, _ = cached_problem(structure, task, build_trajectory(task))
    return task, problem, kin


@pytest.fixture(scope="module", params=["planar_pick_place", "scara_pick_place",
                                        "handling_3t3r"])
def each(request):
    return _problem(request.param)


# -- tests -----------------------------------------------------------------------------------
@pytest.mark.parametrize("iterations", [0, 1, 3, 40])
def test_newton_equals_b185a20(each, iterations):
    """q, error and Jacobian of `ik.newton` as the old step computed them, bit for bit, for
    2T1R, 3T1R and 3T3R, with diverging, non-finite and exactly singular samples."""
    _, problem, kin = each
    rng = np.random.default_rng(7)
    count = 64
    rho = problem.rho_lo + (problem.rho_hi - problem.rho_lo) * rng.random((count,
                                                                           problem.rho_lo.size))
    q0 = problem.q_lo + (problem.q_hi - problem.q_lo) * rng.random((count, problem.n))
    q0[3] = np.nan  # a failed sample
    q0[5, 0] = np.inf
    q0[9] = 1e200  # overflows
    kp = problem.kp
    pd, rd = np.tile(kp.position_m[0], (count, 1)), np.tile(kp.rotation[0], (count, 1, 1))
    for tol in (1e-12, 1e-14):
        want = _old_newton(problem, kin, q0, rho, pd, rd, iterations, tol)
        got = ik.newton(problem, kin, q0, rho, pd, rd, iterations, tol, jacobian=True)
        for g, w in zip(got, want):
            assert np.array_equal(g, w, equal_nan=True)
    # a shared rho (the full-trajectory IK's) as well
    want = _old_newton(problem, kin, q0, rho[0], pd, rd, iterations, 1e-12)
    got = ik.newton(problem, kin, q0, rho[0], pd, rd, iterations, 1e-12, jacobian=True)
    for g, w in zip(got, want):
        assert np.array_equal(g, w, equal_nan=True)


def test_solve_equals_b185a20_on_bad_and_singular_systems():
    rng = np.random.default_rng(3)
    for n in (3, 4, 6):
        a = rng.normal(size=(40, n, n))
        b = rng.normal(size=(40, n))
        a[2] = 0.0  # singular
        a[4, :, 0] = a[4, :, 1]  # singular
        a[6, 1, 1] = np.nan
        b[8, 0] = np.inf
        for aa, bb in ((a, b), (a[10:], b[10:]), (a[:3], b[:3])):
            got, want = ik.solve(aa, bb), _old_solve(aa, bb)
            assert np.array_equal(got, want, equal_nan=True) and got.flags.c_contiguous


def test_task_error_equals_b185a20(each):
    _, problem, kin = each
    rng = np.random.default_rng(11)
    q = problem.q_lo + (problem.q_hi - problem.q_lo) * rng.random((50, problem.n))
    q[4] = np.nan
    rho = (problem.rho_lo + problem.rho_hi) / 2
    p, rot, _ = kin.pose_jacobian(q, rho)
    traj = problem.traj
    got = ik.task_error(problem, p, rot, traj.position_m[:50], traj.rotation[:50])
    want = _old_task_error(problem, p, rot, traj.position_m[:50], traj.rotation[:50])
    assert got.shape == want.shape and np.array_equal(got, want, equal_nan=True)
    assert got.flags.c_contiguous


@pytest.mark.parametrize("name", ["planar_pick_place", "scara_pick_place"])
def test_pruning_at_every_keypoint_gives_the_old_starts(name, monkeypatch):
    """Samples that fail a later keypoint (inverse kinematics, a sign change of det J, the
    travel) are not carried on: the screened starts, the samples drawn and the generator's
    state are b185a20's bit for bit, with bodies (thick links: collisions) and without; and
    samples were pruned at later keypoints (the new path ran)."""
    task, _, _ = _problem(name)
    later = []
    real = S._batch

    def counted(problem, kin, rho, q, prune=False):
        out = real(problem, kin, rho, q, prune)
        err = out[5]
        # finite at the first keypoint and at a later one, infinite at the last
        later.append(int(np.sum(np.isfinite(err[:, 1]) & np.isinf(err[:, -1]))))
        return out
    for bodies in (BodySettings(link_radius_m=0.05, self_collision=True), BodySettings()):
        t = dataclasses.replace(task, bodies=bodies)
        structure = (examples.planar_rrr if name.startswith("planar") else
                     examples.scara_rrpr)()
        problem, kin, _ = cached_problem(structure, t, build_trajectory(t))
        got = {}
        for batch in (counted, _old_batch):
            monkeypatch.setattr(S, "_batch", batch)
            rng = np.random.default_rng(21)
            starts, drawn = S.generate_starts(problem, kin, rng, 8, 0)
            got[batch] = starts, drawn, rng.bit_generator.state
        (a, da, sa), (b, db, sb) = got[counted], got[_old_batch]
        assert da == db and sa == sb and len(a) == len(b) > 0
        for x, y in zip(a, b):
            for field in ("rho", "centre", "q", "qd", "qdd"):
                assert np.array_equal(getattr(x, field), getattr(y, field)), field
            assert (x.sign, x.screened, x.violation) == (y.sign, y.screened, y.violation)
    assert sum(later) > 0


def test_trajectory_q_then_trajectory_ik_equal_the_computation(monkeypatch):
    """The active set's check takes q alone (`trajectory_q`); the candidate's
    `trajectory_ik` of the same keypoint values then computes the rates from the q and
    Jacobian kept, with no Newton step: the same four arrays bit for bit as
    `_trajectory_ik` computed at once, returned as copies."""
    task, problem, kin = _problem("scara_pick_place")
    st = S.generate_starts(problem, kin, np.random.default_rng(5), 2)[0][0]
    args = (st.rho, st.q, st.qd, st.qdd)
    kin._ik_memo.clear()
    direct = ik._trajectory_ik(problem, kin, *args)
    q = ik.trajectory_q(problem, kin, *args)
    assert np.array_equal(q, direct[0])
    q[:] = np.nan  # the memo keeps its own
    steps = []
    real = ik.newton
    monkeypatch.setattr(ik, "newton", lambda *a, **k: steps.append(1) or real(*a, **k))
    full = ik.trajectory_ik(problem, kin, *args)
    assert not steps and len(full) == 4
    assert all(np.array_equal(a, b) for a, b in zip(full, direct))
    full[1][:] = np.nan
    assert np.array_equal(ik.trajectory_q(problem, kin, *args), direct[0])
    assert all(np.array_equal(a, b) for a, b in zip(ik.trajectory_ik(problem, kin, *args),
                                                    direct))
    assert not steps
    moved = (args[0], args[1] + 1e-3, args[2], args[3])
    assert not np.array_equal(ik.trajectory_q(problem, kin, *moved), direct[0]) and steps
    assert math.isfinite(float(direct[0].sum()))


def _old_endpoints(bodies, frames, t_ee):
    """b185a20's `RobotBodies.endpoints`."""
    allf = np.concatenate([np.asarray(frames, float), np.asarray(t_ee, float)[:, None]], axis=1)

    def place(fi, pts):
        f = allf[:, fi]
        r = f[..., :3, :3]
        return (r[..., 0] * pts[:, 0, None] + r[..., 1] * pts[:, 1, None]
                + r[..., 2] * pts[:, 2, None]) + f[..., :3, 3]
    pa = np.array([b.point_a for b in bodies.bodies]).reshape(-1, 3)
    pb = np.array([b.point_b for b in bodies.bodies]).reshape(-1, 3)
    return (place([b.frame_a for b in bodies.bodies], pa),
            place([b.frame_b for b in bodies.bodies], pb))


def test_endpoints_equal_b185a20_in_values_and_layout():
    """`RobotBodies.endpoints` with the samples innermost: the old values bit for bit, laid
    out as the old ones (body by body: the distance functions read one body's samples)."""
    from synth_cli.bodies import RobotBodies, frames_at
    from synth_cli.symbolic import build_model
    from tests.chains import random_chain
    from tests.test_bodies_coal import _settings

    for seed in range(8):
        rng = np.random.default_rng(900 + seed)
        chain, rho = random_chain(rng)
        bodies = RobotBodies(chain, _settings(rng), payload_com_m=rng.uniform(-0.1, 0.1, 3))
        model = build_model(chain)
        for count in (2, 7, 64, 1000):
            q = rng.uniform(-math.pi, math.pi, (count, chain.n))
            q[0] = np.nan
            fr = frames_at(model, q, rho)
            for got, ref in zip(bodies.endpoints(*fr), _old_endpoints(bodies, *fr)):
                assert got.shape == ref.shape and got.strides == ref.strides
                assert np.array_equal(got, ref, equal_nan=True)
