"""Loop 2's work outside IPOPT against the code it replaced (main c069760), bit for bit:
`ik.newton` no longer evaluates the kinematics again at the root its last step stopped at,
and hands that evaluation's Jacobian to `ik.rates` (the start screening and the full-trajectory
inverse kinematics)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from synth_cli.kinematics import examples, ik
from synth_cli.kinematics.problems import cached_problem
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _old_newton(problem, kin, q0, rho, p_des, rot_des, iterations, tol=1e-14):
    """c069760's `ik.newton`: the steps, then the error evaluated again at the result."""
    q = np.array(q0, dtype=float)
    eye = np.eye(problem.n)
    for _ in range(iterations):
        with np.errstate(all="ignore"):
            q, err, done, _ = ik._newton_step(problem, kin, q, rho, p_des, rot_des, eye, tol)
        if done:
            break
    with np.errstate(all="ignore"):
        p, rot, _ = kin.pose_jacobian(q, rho)
        err = np.abs(ik.task_error(problem, p, rot, p_des, rot_des)).max(axis=1)
    return q, np.where(np.isfinite(err), err, np.inf)


def _old_rates(problem, kin, q, rho, twist, twist_rate, jac=None):
    """c069760's `ik.rates`: its own Jacobian evaluation, whatever the caller has."""
    return _OLD_RATES(problem, kin, q, rho, twist, twist_rate)


_OLD_RATES = ik.rates


def _old_code(monkeypatch):
    from synth_cli.kinematics import starts

    def newton(*a, jacobian=False, **k):
        q, err = _old_newton(*a, **k)
        return (q, err, None) if jacobian else (q, err)
    for mod in (ik, starts):
        monkeypatch.setattr(mod, "newton", newton)
        monkeypatch.setattr(mod, "rates", _old_rates)


@pytest.fixture(scope="module")
def industrial():
    task = load_task(TASKS / "handling_3t3r.yaml")
    problem, kin, _ = cached_problem(examples.industrial_6r(), task, build_trajectory(task))
    return problem, kin


def _calls(kin, monkeypatch):
    count = [0]
    real = type(kin).pose_jacobian

    def counted(self, q, rho):
        count[0] += 1
        return real(self, q, rho)
    monkeypatch.setattr(type(kin), "pose_jacobian", counted)
    return count


@pytest.mark.parametrize("iterations", [0, 1, 3, 40])
def test_newton_equals_old_and_its_jacobian_is_the_kinematics_at_q(industrial, iterations,
                                                                   monkeypatch):
    problem, kin = industrial
    rng = np.random.default_rng(5)
    count = 64
    rho = problem.rho_lo + (problem.rho_hi - problem.rho_lo) * rng.random((count,
                                                                           problem.rho_lo.size))
    q0 = problem.q_lo + (problem.q_hi - problem.q_lo) * rng.random((count, problem.n))
    kp = problem.kp
    pd, rd = np.tile(kp.position_m[0], (count, 1)), np.tile(kp.rotation[0], (count, 1, 1))
    want_q, want_err = _old_newton(problem, kin, q0, rho, pd, rd, iterations, 1e-12)
    calls = _calls(kin, monkeypatch)
    q, err, jac = ik.newton(problem, kin, q0, rho, pd, rd, iterations, 1e-12, jacobian=True)
    used = calls[0]
    np.testing.assert_array_equal(q, want_q)
    np.testing.assert_array_equal(err, want_err)
    np.testing.assert_array_equal(jac, kin.pose_jacobian(q, rho)[2])
    assert ik.newton(problem, kin, q0, rho, pd, rd, iterations, 1e-12)[1].tobytes() == \
        err.tobytes()
    # converged samples only (the steps stop at the root): the last step's evaluation is the
    # answer, one call fewer than before
    ok = want_err <= 1e-12
    if iterations == 40 and ok.any():
        sub = np.flatnonzero(ok)
        calls[0] = 0
        ik.newton(problem, kin, want_q[sub], rho[sub], pd[sub], rd[sub], 5, 1e-12)
        assert calls[0] == 1  # old: the step that finds the root and the evaluation after it
    assert used <= iterations + 1


def test_screened_starts_and_trajectory_ik_equal_old_code(industrial, monkeypatch):
    """The screened starts (and the generator's state after them), and the full-trajectory
    inverse kinematics of one, are the old code's bit for bit."""
    from synth_cli.kinematics.starts import generate_starts

    problem, kin = industrial

    def run():
        rng = np.random.default_rng(21)
        starts, drawn = generate_starts(problem, kin, rng, 8, 0)
        st = starts[0]
        kin._ik_memo.clear()
        traj = ik.trajectory_ik(problem, kin, st.rho, st.q, st.qd, st.qdd)
        return starts, drawn, rng.bit_generator.state, traj
    new = run()
    with monkeypatch.context() as m:
        _old_code(m)
        old = run()
    assert new[1] == old[1] and new[2] == old[2] and len(new[0]) == len(old[0]) > 0
    for a, b in zip(new[0], old[0]):
        for name in ("rho", "centre", "q", "qd", "qdd"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        assert (a.sign, a.screened, a.violation) == (b.sign, b.screened, b.violation)
    for a, b in zip(new[3], old[3]):
        np.testing.assert_array_equal(a, b)


def test_row_set_solvers_share_one_graph_and_solve_as_built_alone(monkeypatch):
    """`nlp_rows`: the second solver (warm after cold, cold after warm) of a row set is built
    from the first one's NLP graph, with no second build, and solves as the solver built on
    its own graph in a fresh problem (the old code built a graph, and a cold solver, for
    each) bit for bit."""
    import dataclasses

    from synth_cli.bodies import BodySettings
    from synth_cli.kinematics import NominalLinks
    from synth_cli.kinematics import nlp as N
    from synth_cli.kinematics.starts import generate_starts

    task = load_task(TASKS / "planar_pick_place.yaml")
    task = dataclasses.replace(task, bodies=BodySettings(link_radius_m=0.02,
                                                         self_collision=True))
    traj = build_trajectory(task)
    builds = []
    real = N.Loop2Problem._build

    def counted(self, *a, **k):
        builds.append(k.get("solver", True))
        return real(self, *a, **k)
    monkeypatch.setattr(N.Loop2Problem, "_build", counted)

    def fresh():
        problem = N.Loop2Problem(examples.planar_rrr(), task, traj)
        return problem, ik.BatchKinematics(problem)
    problem, kin = fresh()
    unit = problem.rowfns.plane_unit_of_row
    cols = tuple(int(c) for c in np.flatnonzero(unit >= 0)[:2])  # self pairs: planes
    assert cols
    st = generate_starts(problem, kin, np.random.default_rng(4), 1)[0][0]
    lbx, ubx = problem.x_bounds()
    x0 = np.clip(problem.pack(st.rho, st.centre, st.q, st.qd, st.qdd, NominalLinks()), lbx,
                 ubx)
    p = problem.parameters(NominalLinks(), st.sign)

    def solve(problem, warm):
        solver, lbg, ubg, planes = problem.nlp_rows(cols, warm)
        w0 = problem.rowfns.plane_x0(x0, planes)
        free = np.tile(np.r_[1.0, 1.0, 1.0, np.inf], w0.size // 4)
        sol = solver(x0=np.concatenate([x0, w0]), lbx=np.concatenate([lbx, -free]),
                     ubx=np.concatenate([ubx, free]), lbg=lbg, ubg=ubg, p=p)
        return np.asarray(sol["x"]).ravel(), solver.stats()["iter_count"]
    for first in (False, True):
        problem, _ = fresh()
        builds.clear()
        a = solve(problem, first)
        b = solve(problem, not first)
        assert builds == [False]  # one graph, no solver that nothing uses
        alone = {}
        for warm in (first, not first):
            other, _ = fresh()
            alone[warm] = solve(other, warm)
        np.testing.assert_array_equal(a[0], alone[first][0])
        np.testing.assert_array_equal(b[0], alone[not first][0])
        assert (a[1], b[1]) == (alone[first][1], alone[not first][1])
