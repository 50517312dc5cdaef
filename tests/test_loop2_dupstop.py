"""Loop 2's early stop of a start converging to an optimum an earlier start found
(kinematics/dupstop.py): IPOPT's intermediate callback ends the start, the start is recorded
as that optimum's duplicate, and the candidates stay those of the run without the stop."""

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from synth_cli.kinematics import dupstop, examples, multistart, problems, synthesize
from synth_cli.kinematics.result import SolverStatus
from synth_cli.task import build_trajectory, load_task

TINY = Path(__file__).parent / "resources" / "tiny_2t1r.yaml"


def test_the_callback_ends_ipopt_with_a_user_stop_and_the_current_iterate():
    """CasADi's `iteration_callback` sees every iterate (x, f, g); True from the watch ends
    the solve with User_Requested_Stop at that iterate (the Rosenbrock valley)."""
    x = ca.MX.sym("x", 2)
    f = (1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            "iteration_callback": dupstop._Iterates(2, 1)}
    solver = ca.nlpsol("rosenbrock", "ipopt", {"x": x, "f": f, "g": x[0] + x[1]}, opts)
    seen = []

    class Stop(dupstop.Watch):
        def __call__(self, x, f, g):
            seen.append((x.copy(), f, g.copy()))
            return len(seen) == 4
    with dupstop.watching(Stop([], [-10], [10], np.ones(2), np.arange(0))):
        sol = solver(x0=[-1, 1], lbg=-10, ubg=10)
    assert solver.stats()["return_status"] == "User_Requested_Stop"
    assert solver.stats()["iter_count"] == 3 and len(seen) == 4
    np.testing.assert_array_equal(np.asarray(sol["x"]).ravel(), seen[-1][0])
    assert seen[-1][2][0] == pytest.approx(seen[-1][0].sum())
    seen.clear()
    sol = solver(x0=[-1, 1], lbg=-10, ubg=10)  # no watch: IPOPT goes on to the optimum
    assert solver.stats()["return_status"] == "Solve_Succeeded" and not seen
    np.testing.assert_allclose(np.asarray(sol["x"]).ravel(), [1, 1], atol=1e-6)


def _tiny(starts=3):
    task = load_task(TINY)
    return dataclasses.replace(task, solver=dataclasses.replace(task.solver, starts=starts,
                                                                candidates=3))


def _run(monkeypatch, on: bool, twice: bool):
    """synthesize on the tiny planar task with the rule on or off (NLPs built anew);
    `twice`: the screened starts each given twice in a row (the second of a pair starts
    where the first did, so it converges to the first's optimum)."""
    monkeypatch.setattr(dupstop, "DUP_STOP", on)
    problems.clear()
    real = multistart.generate_starts

    def doubled(problem, kin, rng, count, fallback):
        got, drawn = real(problem, kin, rng, count, fallback)
        return [s for s in got for _ in range(2)], drawn
    if twice:
        monkeypatch.setattr(multistart, "generate_starts", doubled)
    task = _tiny()
    try:
        return synthesize(examples.planar_rrr(), task, np.random.default_rng(5),
                          trajectory=build_trajectory(task))
    finally:
        monkeypatch.setattr(multistart, "generate_starts", real)
        problems.clear()


def test_a_repeated_start_is_stopped_as_a_duplicate_and_the_candidates_stay(monkeypatch):
    off = _run(monkeypatch, False, twice=True)
    on = _run(monkeypatch, True, twice=True)
    assert off.feasible and on.feasible
    assert len(off.starts) == len(on.starts) == 6
    assert not any(s.status is SolverStatus.DUPLICATE for s in off.starts)
    for k in range(0, 6, 2):  # the first of each pair runs as before
        assert on.starts[k].status is off.starts[k].status
        assert on.starts[k].iterations == off.starts[k].iterations
    stopped = [k for k in range(1, 6, 2) if on.starts[k].status is SolverStatus.DUPLICATE]
    # the second of a pair whose first converged is stopped before IPOPT's end, at its
    # optimum (the objective IPOPT reached there without the stop)
    pairs = [k for k in range(1, 6, 2) if off.starts[k - 1].status.converged]
    assert pairs and stopped == pairs
    for k in stopped:
        assert on.starts[k].iterations < off.starts[k].iterations
        assert on.starts[k].objective == on.starts[k - 1].objective
        assert on.starts[k].objective == pytest.approx(off.starts[k].objective, rel=1e-8)
    # the same candidates (the copies of an optimum are dropped either way)
    assert [c.objectives.total for c in on.candidates] == \
        [c.objectives.total for c in off.candidates]
    for a, b in zip(on.candidates, off.candidates):
        np.testing.assert_array_equal(a.rho_vector, b.rho_vector)
        np.testing.assert_array_equal(a.q, b.q)


def test_the_rule_is_deterministic_and_off_is_the_run_without_it(monkeypatch):
    """Same seed, same records with the rule on; the rule off without a callback and with
    one that never stops give the same iterations (the callback only reads)."""
    a = _run(monkeypatch, True, twice=False)
    b = _run(monkeypatch, True, twice=False)
    assert [(s.status, s.iterations, s.objective) for s in a.starts] == \
        [(s.status, s.iterations, s.objective) for s in b.starts]
    off = _run(monkeypatch, False, twice=False)
    monkeypatch.setattr(dupstop, "TOL_DESIGN", -1.0)  # attached, never fires
    monkeypatch.setattr(dupstop, "TOL_SIGNATURE", -1.0)
    never = _run(monkeypatch, True, twice=False)
    assert [(s.status, s.iterations, s.objective) for s in never.starts] == \
        [(s.status, s.iterations, s.objective) for s in off.starts]
    assert [c.objectives.total for c in a.candidates] == \
        [c.objectives.total for c in off.candidates]
