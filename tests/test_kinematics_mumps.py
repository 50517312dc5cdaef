"""`nlp.MUMPS_ORDER`: MUMPS' fill-reducing ordering (IPOPT's mumps_pivot_order) per task DoF.
3T3R's solvers get METIS, the others MUMPS' own choice; IPOPT receives the option (an invalid
value makes it refuse to build the solver), and a 3T3R multistart reaches the same optima with
it as with MUMPS' choice."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from synth_cli.kinematics import examples, nlp, problems, synthesize
from synth_cli.kinematics.nlp import Loop2Problem
from synth_cli.dof import TaskDoF
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"
ORDER = "ipopt.mumps_pivot_order"


@pytest.fixture(scope="module")
def industrial():
    task = load_task(TASKS / "handling_3t3r.yaml")
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, starts=2))
    return task, build_trajectory(task)


def test_the_ordering_per_dof():
    assert nlp.MUMPS_ORDER[TaskDoF.GENERAL] == {ORDER: 5}
    assert nlp.MUMPS_ORDER[TaskDoF.PLANAR] == nlp.MUMPS_ORDER[TaskDoF.SCHOENFLIES] == {}
    task = load_task(TASKS / "planar_pick_place.yaml")
    planar = Loop2Problem(examples.planar_rrr(), task, build_trajectory(task))
    planar.nlp_free  # noqa: B018
    planar.nlp  # noqa: B018
    assert all(ORDER not in opts for _, opts in planar._specs.values())


def test_every_3t3r_solver_gets_it_and_ipopt_reads_it(industrial, monkeypatch):
    """The free and the full NLP (and so their warm solvers, which add to the same options)
    carry the ordering; IPOPT checks it when a solver is built and refuses a value it does not
    accept, so the option is IPOPT's own and reaches it (a misspelt one would fail as well, a
    dropped one would not)."""
    task, traj = industrial
    problem = Loop2Problem(examples.industrial_6r(), task, traj)
    problem.nlp_free  # noqa: B018
    problem.nlp  # noqa: B018
    assert problem._specs and all(opts[ORDER] == 5 for _, opts in problem._specs.values())
    monkeypatch.setitem(nlp.MUMPS_ORDER, TaskDoF.GENERAL, {ORDER: 99})
    bad = Loop2Problem(examples.industrial_6r(), task, traj)
    with pytest.raises(RuntimeError, match="Invalid options were detected by Ipopt"):
        bad.nlp_free  # noqa: B018


def test_3t3r_multistart_same_optima_with_metis_and_mumps_choice(industrial, monkeypatch):
    """The ordering changes the factorization's rounding only: every start of the industrial
    6R converges with both, to the same objective (1e-6 relative), and the candidates agree."""
    task, traj = industrial
    s = examples.industrial_6r()
    runs = {}
    for name, order in (("mumps", {}), ("metis", {ORDER: 5})):
        monkeypatch.setitem(nlp.MUMPS_ORDER, TaskDoF.GENERAL, order)
        problems.clear()  # the solvers are built with the ordering in place
        runs[name] = synthesize(s, task, np.random.default_rng(3), trajectory=traj)
    problems.clear()
    a, b = runs["mumps"], runs["metis"]
    assert len(a.starts) == len(b.starts) == task.solver.starts
    for sa, sb in zip(a.starts, b.starts):
        assert sa.status.converged and sb.status.converged
        assert sb.objective == pytest.approx(sa.objective, rel=1e-6)
    assert [c.objectives.total for c in b.candidates] == pytest.approx(
        [c.objectives.total for c in a.candidates], rel=1e-6)
