"""Separating planes only at some keypoints (`Loop2Problem.nlp_rows_at`,
kinematics/activeset.py PLANE_KEYPOINTS): the NLP's layout and derivatives against CasADi's
own, and the active set with it on: planes only at the keypoints where a pair came close, the
pair's clearance row at the others, and every candidate clears every pair by the safety
distance on every sample (exact distances, which equal Coal: test_bodies_coal.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from synth_cli.bodies import BodySettings, Environment, Obstacle, ShapeKind
from synth_cli.kinematics import NominalLinks, activeset, examples, synthesize
from synth_cli.kinematics.activeset import PLANE, solve_start
from synth_cli.kinematics.nlp import Loop2Problem
from synth_cli.kinematics.problems import cached_problem
from synth_cli.kinematics.starts import generate_starts
from synth_cli.task import build_trajectory, load_task
from tests.nlp_reference import assert_same_derivatives, reference_solver

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def test_planes_at_some_keypoints_layout_and_derivatives():
    """Planes of two units at different keypoints, their rows as rows at others, a sphere's
    rows everywhere: x is the NLP's x followed by 4 variables per plane and keypoint (in
    keypoint order), g has one block per distinct set, and jac_g and the Hessian equal
    CasADi's own derivatives of the same NLP."""
    task = load_task(TASKS / "planar_pick_place.yaml")
    env = Environment((Obstacle("box", ShapeKind.BOX, (0.1, 0.1, 0.1), (0.0, 0.8, 0.0)),
                       Obstacle("ball", ShapeKind.SPHERE, (0.05,), (0.0, -0.7, 0.0))))
    task = dataclasses.replace(task, environment=env, bodies=BodySettings(link_radius_m=0.02))
    problem = Loop2Problem(examples.planar_rrr(), task, build_trajectory(task))
    m, nc, unit = problem.m, problem.n_clearance, problem.plane_unit_of_row
    self_row = int(np.flatnonzero([u >= 0 and problem.plane_units[u][0] == "self"
                                   for u in unit])[0])
    box_row = int(np.flatnonzero([u >= 0 and problem.plane_units[u][0] == "box"
                                  for u in unit])[0])
    ball_rows = np.flatnonzero(unit < 0)
    assert ball_rows.size
    planes_at = np.zeros((m, nc), dtype=bool)
    planes_at[[0, 1, 5], self_row] = True
    planes_at[[1, 2], box_row] = True
    rows_at = np.zeros((m, nc), dtype=bool)
    rows_at[:, ball_rows] = True
    rows_at[[3, 4, 6], self_row] = True  # the pair's row where it has no plane
    solver, lbg, ubg, planes = problem.nlp_rows_at(rows_at, planes_at)
    assert len(planes) == m
    assert planes[0] == (unit[self_row],) and planes[3] == () and planes[5] == planes[0]
    assert set(planes[1]) == {unit[self_row], unit[box_row]} and planes[2] == (unit[box_row],)
    n_units = 3 + 2
    assert solver.size_in("x0")[0] == problem.nx + 4 * n_units
    free = problem.nlp_free[0]
    n_rows = 5 * 3 + 11 * 2 + m * ball_rows.size + 3
    assert solver.size_out("g")[0] == free.size_out("g")[0] + n_rows == lbg.size == ubg.size
    which = tuple(tuple(int(c) for c in np.flatnonzero(a)) for a in rows_at)
    spec, _ = problem._specs[(which, planes)]
    rng = np.random.default_rng(5)
    x = rng.normal(size=problem.nx) * 0.5
    w = problem.plane_x0(x, planes)
    assert w.size == 4 * n_units
    p = np.concatenate([[1.0], NominalLinks().vector(problem.n)])
    assert_same_derivatives(solver, reference_solver(spec), np.concatenate([x, w]), p,
                            rng.normal(size=lbg.size))
    # the same planes at every keypoint and no plane's rows as rows: nlp_rows's NLP
    every = np.zeros((m, nc), dtype=bool)
    every[:, self_row] = True
    flat = problem.nlp_rows_at(np.zeros((m, nc), dtype=bool), every)
    assert flat[0] is problem.nlp_rows((self_row,))[0]


def _planar():
    task = load_task(TASKS / "planar_pick_place.yaml")
    task = dataclasses.replace(task, bodies=BodySettings(link_radius_m=0.02))
    problem, kin, _ = cached_problem(examples.planar_rrr(), task, build_trajectory(task))
    return task, problem, kin


def test_planes_only_where_a_pair_came_close(monkeypatch):
    """With PLANE_KEYPOINTS, a start whose optimum without rows collides gets the colliding
    pair's plane at some keypoints only (its row at the others); a converged result
    satisfies every clearance row of the full NLP at the keypoints."""
    monkeypatch.setattr(activeset, "PLANE_KEYPOINTS", True)
    task, problem, kin = _planar()
    starts, _ = generate_starts(problem, kin, np.random.default_rng(task.seed), 6)
    tol = task.solver.constr_viol_tol
    partial = 0
    for st in starts:
        lbx, ubx = problem.x_bounds()
        x0 = np.clip(problem.pack(st.rho, st.centre, st.q, st.qd, st.qdd, NominalLinks()),
                     lbx, ubx)
        run = solve_start(problem, kin, x0, lbx, ubx,
                          problem.parameters(NominalLinks(), st.sign))
        if run.status not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            continue
        assert np.asarray(problem.clearance_values(run.x)).min() >= -tol
        if run.rows is not None:
            assert run.rows.shape == (problem.m, problem.n_clearance)
            plane = (run.rows & PLANE).astype(bool)
            kps = plane.any(axis=1).sum()
            partial += bool(0 < kps < problem.m)
    assert partial  # planes at some keypoints, not at all


def test_candidates_clear_every_sample_with_planes_at_some_keypoints(monkeypatch):
    """Loop 2 of the planar example (its optimum without bodies collides) with
    PLANE_KEYPOINTS: feasible, and every candidate clears every pair by the safety distance
    on every sample (exact distances; Coal on every 7th sample)."""
    pytest.importorskip("coal")
    from tests.test_collision_synthesis import _clearances, _coal_min
    monkeypatch.setattr(activeset, "PLANE_KEYPOINTS", True)
    task = load_task(TASKS / "planar_pick_place.yaml")
    structure = examples.planar_rrr()
    result = synthesize(structure, task, np.random.default_rng(task.seed))
    assert result.feasible, result.reason
    safety = task.environment.safety_distance_m
    for cand in result.candidates:
        bodies, a, b, cl = _clearances(task, structure, cand)
        assert cl.values.min() >= safety - 1e-6
        assert _coal_min(bodies, a, b, task.environment) >= safety - 1e-6
