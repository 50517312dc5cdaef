"""What must hold for bodies in loop 2: an optimum that collides without the bodies or the
environment is replaced by designs that clear by the safety distance on every sample (checked
by Coal as well), and a trajectory through an obstacle makes the structure infeasible with a
reason that names the obstacle."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from synth_cli.bodies import BodySettings, Environment, Obstacle, ShapeKind, frames_at
from synth_cli.kinematics import examples, synthesize
from synth_cli.kinematics.problems import cached_problem
from synth_cli.task import build_trajectory, load_task

coal = pytest.importorskip("coal")
TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _clearances(task, structure, cand):
    """Exact clearances of a candidate on every sample with the task's bodies."""
    problem, _, _ = cached_problem(structure, task, build_trajectory(task))
    a, b = problem.bodies.endpoints(*frames_at(build_model_of(cand), cand.q,
                                               cand.rho_vector))
    return problem.bodies, a, b, problem.bodies.clearances(a, b, task.environment)


def build_model_of(cand):
    from synth_cli.symbolic import build_model
    return build_model(cand.chain)


def _coal_min(bodies, a, b, env, pairs_only=False) -> float:
    """Smallest Coal distance over the samples: self pairs and obstacles."""
    from tests.test_bodies_coal import capsule, coal_distance, obstacle_geometry
    r = bodies.radii
    out = np.inf
    for s in range(0, a.shape[0], 7):
        for i, k in bodies.self_pairs:
            out = min(out, coal_distance(*capsule(a[s, i], b[s, i], r[i]),
                                         *capsule(a[s, k], b[s, k], r[k])))
        for ob in env.obstacles:
            for i in range(len(bodies.bodies)):
                out = min(out, coal_distance(*capsule(a[s, i], b[s, i], r[i]),
                                             *obstacle_geometry(ob)))
    return out


def test_self_collision_moves_the_planar_optimum():
    task = load_task(TASKS / "planar_pick_place.yaml")
    structure = examples.planar_rrr()
    free = dataclasses.replace(task, bodies=BodySettings(self_collision=False))
    loose = synthesize(structure, free, np.random.default_rng(task.seed))
    assert loose.feasible
    # with the nominal bodies the unconstrained optimum collides with itself
    on = task
    _, _, _, cl = _clearances(on, structure, loose.candidates[0])
    safety = on.environment.safety_distance_m
    assert cl.values.min() < safety
    result = synthesize(structure, on, np.random.default_rng(task.seed))
    assert result.feasible, result.reason
    for cand in result.candidates:
        bodies, a, b, cl = _clearances(on, structure, cand)
        assert cl.values.min() >= safety - 1e-6
        assert _coal_min(bodies, a, b, on.environment) >= safety - 1e-6


def _scara_with(env):
    task = load_task(TASKS / "scara_pick_place.yaml")
    return dataclasses.replace(task, environment=env)


def test_an_obstacle_moves_the_scara_optimum():
    structure = examples.scara_rrpr()
    plain = _scara_with(Environment())
    loose = synthesize(structure, plain, np.random.default_rng(1))
    assert loose.feasible
    cand = loose.candidates[0]
    # a ball on the optimum's first link at mid-trajectory
    from synth_cli.symbolic import build_model
    frames, _ = frames_at(build_model(cand.chain), cand.q[[500]], cand.rho_vector)
    centre = tuple((frames[0, 1, :3, 3] + frames[0, 2, :3, 3]) / 2)
    env = Environment((Obstacle("post", ShapeKind.SPHERE, (0.05,), centre),))
    task = _scara_with(env)
    _, _, _, cl = _clearances(task, structure, cand)
    assert cl.values.min() < 0  # the old optimum hits the post
    result = synthesize(structure, task, np.random.default_rng(1))
    assert result.feasible, result.reason
    for c in result.candidates:
        bodies, a, b, cl = _clearances(task, structure, c)
        assert cl.values.min() >= env.safety_distance_m - 1e-6
        assert _coal_min(bodies, a, b, env) >= env.safety_distance_m - 1e-6


def test_a_trajectory_through_an_obstacle_is_infeasible_with_a_reason():
    env = Environment((Obstacle("wall", ShapeKind.BOX, (0.3, 0.04, 0.6), (0.45, 0.0, 0.1)),))
    task = _scara_with(env)
    # no sampled design passes the screening: by default infeasible at once; with the
    # unscreened fallback starts IPOPT runs and the reason names the obstacle
    quick = synthesize(examples.scara_rrpr(), task, np.random.default_rng(1))
    assert not quick.feasible and "inside the limits" in quick.reason
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver, fallback_starts=2))
    result = synthesize(examples.scara_rrpr(), task, np.random.default_rng(1))
    assert not result.feasible
    assert "obstacle wall" in result.reason and "t = " in result.reason, result.reason


def test_ipopt_infeasible_at_the_clearance_rows_names_the_pair(tmp_path):
    """A ball 15 mm (plus radii) above the first waypoint: every screened start clears the
    safety distance (10 mm) there, but no design reaches the NLP's 20 mm, so IPOPT ends
    infeasible from every start; the reason names the pair, the keypoint's time and the
    clearance of the closest last iterate (by hand: the 20 mm capsule of the last link ends
    at the tool point, 85 mm below the centre of the 50 mm ball at t = 0: 15 mm)."""
    import yaml
    raw = yaml.safe_load((TASKS.parent / "tests" / "resources" / "tiny_2t1r.yaml").read_text())
    raw["environment"] = {"obstacles": [{"name": "ball", "kind": "sphere", "radius_m": 0.05,
                                         "position_m": [0.55, 0.05, 0.085]}]}
    path = tmp_path / "ball.yaml"
    path.write_text(yaml.safe_dump(raw))
    task = load_task(path)
    result = synthesize(examples.planar_rrr(), task, np.random.default_rng(3))
    assert not result.feasible
    assert result.reason.startswith("IPOPT found no feasible design"), result.reason
    assert "obstacle ball at t = 0.000 s (clearance 15.0 mm)" in result.reason, result.reason
    assert "below the NLP's 20.0 mm" in result.reason, result.reason
