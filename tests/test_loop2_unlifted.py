"""Loop 2's NLP without torque variables (`nlp.LIFTED_TORQUES` without the task's DoF: the
objective takes the model torques directly, no tau rows) against the lifted NLP: its
derivatives equal CasADi's own of the same NLP, its objective equals the reported terms and
the lifted NLP's, an optimum of the lifted NLP is one of it (and the other way round) and a
planar structure's loop 2 finds the same best design (slow); its keypoint functions have other
compiled-code cache keys and its problems another in-process cache key."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from synth_cli.dof import TaskDoF
from synth_cli.kinematics import NominalLinks, examples, nlp, problems, synthesize
from synth_cli.kinematics.ik import BatchKinematics
from synth_cli.kinematics.kernels import _entry
from synth_cli.kinematics.nlp import Loop2Problem
from synth_cli.kinematics.starts import generate_starts
from synth_cli.structures import enumerate_structures
from synth_cli.task import build_trajectory, load_task
from tests.nlp_reference import assert_same_derivatives, reference_solver

TASKS = Path(__file__).resolve().parent.parent / "tasks"
CASES = {"planar": ("planar_pick_place.yaml", examples.planar_rrr),
         "scara": ("scara_pick_place.yaml", examples.scara_rrpr)}


@pytest.fixture
def variant(monkeypatch):
    """set(lifted) switches the module constant (problems built afterwards follow it)."""
    problems.clear()
    yield lambda lifted: monkeypatch.setattr(nlp, "LIFTED_TORQUES",
                                             frozenset(TaskDoF) if lifted else frozenset())
    problems.clear()


def _problem(case, lifted, variant, weights=None):
    variant(lifted)
    task_file, make = CASES[case]
    task = load_task(TASKS / task_file)
    if weights:
        task = dataclasses.replace(task, objective=dataclasses.replace(task.objective,
                                                                       **weights))
    return Loop2Problem(make(), task, build_trajectory(task))


WEIGHTS = {"condition": 0.3, "joint_velocity": 0.2, "size": 0.0}


@pytest.mark.parametrize(("case", "weights"), [
    pytest.param("planar", None, marks=pytest.mark.slow), ("scara", WEIGHTS)])
def test_unlifted_derivatives_equal_casadi_ad(case, weights, variant):
    """grad_f, jac_g and the Lagrangian's Hessian (the torque squares' Hessian assembled by
    `_hessian_with_squares`) equal CasADi's own derivatives of the NLP's f and g."""
    problem = _problem(case, False, variant, weights)
    assert not problem.lifted and problem.nb == 3 * problem.n
    solver, *_ = problem.nlp
    reference = reference_solver(problem._spec[0])
    rng = np.random.default_rng(5)
    ng = solver.size_out("g")[0]
    lifted = _problem(case, True, variant, weights)
    # n fewer variables and rows per keypoint
    assert problem.nx == lifted.nx - problem.m * problem.n
    assert ng == lifted.nlp[0].size_out("g")[0] - problem.m * problem.n
    for sign in (1.0, -1.0):
        x = rng.normal(size=problem.nx) * 0.5
        p = np.concatenate([[sign], NominalLinks(3.0, 0.7).vector(problem.n)])
        assert_same_derivatives(solver, reference, x, p, rng.normal(size=ng))


def _starts(problem, n=3):
    kin = BatchKinematics(problem)
    starts, _ = generate_starts(problem, kin, np.random.default_rng(3), n)
    assert starts
    return starts


def test_unlifted_objective_equals_lifted_and_reported_terms(variant):
    """At the same (rho, c, q, qd, qdd) with the lifted torques the model's (`pack`), both
    NLPs' objectives equal the reported total."""
    sub, lifted = _problem("scara", False, variant), _problem("scara", True, variant)
    links = NominalLinks(2.0, 0.9)
    for st in _starts(sub):
        p = sub.parameters(links, st.sign)
        values = []
        for problem in (sub, lifted):
            solver, terms, *_ = problem.nlp
            x = problem.pack(st.rho, st.centre, st.q, st.qd, st.qdd, links)
            values.append(float(solver.get_function("nlp_f")(x, p)))
            values.append(float(terms(x, links.vector(problem.n))[4]))
        assert values == pytest.approx([values[1]] * 4, rel=1e-10, abs=1e-12)


def _solve(problem, x0, p):
    solver, _, lbg, ubg = problem.nlp
    lbx, ubx = problem.x_bounds()
    sol = solver(x0=np.clip(x0, lbx, ubx), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, p=p)
    return solver.stats(), np.asarray(sol["x"]).ravel(), float(sol["f"])


def test_an_optimum_of_one_is_an_optimum_of_the_other(variant):
    """A converged start of either NLP, handed to the other (the lifted torques the model's
    at it), converges there at once to the same objective and point."""
    sub, lifted = _problem("planar", False, variant), _problem("planar", True, variant)
    links = NominalLinks()
    checked = 0
    for st in _starts(sub, 4):
        p = sub.parameters(links, st.sign)
        for a, b in ((sub, lifted), (lifted, sub)):
            stats, x, f = _solve(a, a.pack(st.rho, st.centre, st.q, st.qd, st.qdd, links), p)
            if not stats["success"]:
                continue
            rho, centre, q, qd, qdd = a.unpack(x)
            stats_b, x_b, f_b = _solve(b, b.pack(rho, centre, q, qd, qdd, links), p)
            assert stats_b["success"]
            assert f_b == pytest.approx(f, rel=1e-6)
            for u, v in zip(b.unpack(x_b), (rho, centre, q, qd, qdd)):
                np.testing.assert_allclose(u, v, atol=1e-4)
            checked += 1
    assert checked >= 2


@pytest.mark.slow
def test_planar_loop2_finds_the_same_best_design(variant):
    task = load_task(TASKS / "planar_pick_place.yaml")
    traj = build_trajectory(task)
    structure = next(s for s in enumerate_structures(task.dof) if s.name == "S3RRR1")
    best = []
    for lifted in (True, False):
        variant(lifted)
        problems.clear()
        result = synthesize(structure, task, np.random.default_rng([task.seed, 9]),
                            trajectory=traj)
        assert result.feasible
        best.append(result.candidates[0].objectives.total)
    assert best[1] == pytest.approx(best[0], rel=1e-6)


def test_variants_have_their_own_cache_keys(variant):
    task = load_task(TASKS / "planar_pick_place.yaml")
    traj = build_trajectory(task)
    keys, problem_keys = [], []
    for lifted in (True, False):
        problem = _problem("planar", lifted, variant)
        keys.append([_entry(problem.chain_key, problem._local[name]) for name in ("jac",
                                                                                   "hess")])
        problem_keys.append(problems.problem_key(problem.structure, task, traj))
    for (name_a, key_a), (name_b, key_b) in zip(*keys):
        assert key_a != key_b
    assert problem_keys[0] != problem_keys[1]
