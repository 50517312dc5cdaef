"""2T1R: the tool height is one linear row in rho (kinematics/plane.py), the starts are projected
onto it, and loop 2's optimum keeps the tool point on the task plane z = 0 on every sample when
self-collision avoidance stacks the links (d != 0)."""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize

from synth_cli.kinematics import synthesize
from synth_cli.kinematics.problems import cached_problem
from synth_cli.structures import enumerate_structures
from synth_cli.symbolic import build_model
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _planar():
    task = load_task(TASKS / "planar_pick_place.yaml")
    return task, build_trajectory(task)


def _problem(name):
    task, traj = _planar()
    structure = next(s for s in enumerate_structures(task.dof) if s.name == name)
    return cached_problem(structure, task, traj)[0]


def test_the_row_is_the_tool_height_of_every_planar_structure():
    """a . rho + b against the chain's forward kinematics at fresh random (q, rho)."""
    task, traj = _planar()
    rng = np.random.default_rng(7)
    for s in enumerate_structures(task.dof):
        problem = cached_problem(s, task, traj)[0]
        plane = problem.plane
        assert plane is not None, s.name  # every 2T1R structure of the example has a d
        for _ in range(5):
            rho = problem.rho_lo + (problem.rho_hi - problem.rho_lo) * rng.random(plane.a.size)
            q = problem.q_lo + (problem.q_hi - problem.q_lo) * rng.random(problem.n)
            z = float(np.asarray(problem.kin(q, rho)[0])[2, 0])
            assert z == pytest.approx(rho @ plane.a + plane.b, abs=1e-12), s.name
    # by hand for S3RRR1: base z (fixed at 0) + d1 + d2 + d3 along the parallel z axes
    p = _problem("S3RRR1")
    want = np.array([p.chain.params.index(k) for k in ("d1", "d2", "d3")])
    np.testing.assert_array_equal(np.flatnonzero(p.plane.a), np.sort(want))
    np.testing.assert_allclose(p.plane.a[want], 1.0)
    assert p.plane.rhs == 0.0


def test_projection_is_the_nearest_point_on_the_row_inside_the_bounds():
    p = _problem("S3RRR1")
    plane, lo, hi = p.plane, p.rho_lo, p.rho_hi
    rng = np.random.default_rng(3)
    rho = lo + (hi - lo) * rng.random((6, lo.size))
    rho[0, [p.chain.params.index(k) for k in ("d1", "d2", "d3")]] = 0.6  # a clipped case
    out = plane.project(rho, lo, hi)
    assert plane.violation(out).max() < 1e-12
    assert np.all(out >= lo) and np.all(out <= hi)
    for r, x in zip(rho, out):
        ref = minimize(lambda y, r=r: np.sum((y - r) ** 2), r, method="SLSQP",
                       bounds=list(zip(lo, hi)), options={"ftol": 1e-14, "maxiter": 500},
                       constraints=[{"type": "eq", "fun": lambda y: y @ plane.a - plane.rhs}])
        assert ref.success
        np.testing.assert_allclose(x, ref.x, atol=1e-6)


def _tool_on_the_trajectory(traj, cand):
    """The candidate chain's tool point and the trajectory on every sample, all of x, y, z."""
    fk = build_model(cand.chain).fk.map(traj.n)
    _, t_ee = fk(cand.q.T, np.tile(cand.rho_vector[:, None], (1, traj.n)))
    t_ee = np.asarray(t_ee).reshape(4, traj.n, 4).transpose(1, 0, 2)
    np.testing.assert_allclose(t_ee[:, :3, 3], traj.position_m, atol=1e-8)
    assert cand.check.max_position_error_m <= 1e-8


def _synthesize(task, traj, name):
    structure = next(s for s in enumerate_structures(task.dof) if s.name == name)
    return synthesize(structure, task, np.random.default_rng([task.seed, 9]), trajectory=traj)


@functools.lru_cache(maxsize=None)
def _example_result(name):
    """Loop 2 of one structure on the planar example task (shared by the tests below)."""
    return _synthesize(*_planar(), name)


def test_the_loop2_optimum_keeps_the_tool_on_the_plane():
    """S3PRR1 of the planar example: before the row its optimum put the tool point 0.060 m
    off the plane (d2 + d3 free); now z = 0 on every sample of every candidate."""
    _, traj = _planar()
    result = _example_result("S3PRR1")
    assert result.feasible, result.reason
    for cand in result.candidates:
        _tool_on_the_trajectory(traj, cand)


def test_stacked_links_keep_the_tool_on_the_plane():
    """S3RPR1 with every d in [0.05, 0.6] m: the links must stack (tool height d1 - d3), the
    optimum has d1 = d3 >= 0.05 and the tool point at z = 0 on every sample."""
    task, traj = _planar()
    task = dataclasses.replace(task, link_lengths=dataclasses.replace(
        task.link_lengths, d_m=(0.05, 0.6)))
    result = _synthesize(task, traj, "S3RPR1")
    assert result.feasible, result.reason
    for cand in result.candidates:
        d = dict(cand.rho)
        assert d["d1"] >= 0.05 - 1e-8 and d["d1"] == pytest.approx(d["d3"], abs=1e-9)
        _tool_on_the_trajectory(traj, cand)


def test_the_full_trajectory_check_counts_the_tool_height():
    """The S3PRR1 optimum with d2 moved by 1 mm (x, y and the heading unchanged: d is along
    the parallel z axes) fails the final check with a 1 mm pose error."""
    from synth_cli.kinematics.ik import BatchKinematics, check_trajectory, rates

    _, traj = _planar()
    cand = _example_result("S3PRR1").candidates[0]
    problem = _problem("S3PRR1")
    kin = BatchKinematics(problem)
    shift = np.array([c.offset - p.offset if isinstance(p.offset, float) else 0.0
                      for c, p in zip(cand.chain.joints, problem.chain.joints)])
    rho = cand.rho_vector.copy()
    _, _, js = rates(problem, kin, cand.q + shift, rho, traj.twist, traj.twist_rate)
    sign = cand.start.det_sign
    ok = check_trajectory(problem, kin, rho, cand.q, cand.qd, js, sign, shift)
    assert ok.ok and ok.max_position_error_m < 1e-8, ok.reason
    rho[problem.chain.params.index("d2")] += 1e-3
    off = check_trajectory(problem, kin, rho, cand.q, cand.qd, js, sign, shift)
    assert not off.ok and "inverse kinematics fails" in off.reason
    assert off.max_position_error_m == pytest.approx(1e-3, rel=1e-9)
