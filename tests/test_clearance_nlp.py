"""The loop-2 NLP's clearance constraints (kinematics/clearance.py) against the exact
distances of synth_cli.bodies, and their derivatives against central finite differences."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from synth_cli.bodies import (BodySettings, Environment, InstallationSpace, Obstacle,
                              RobotBodies, ShapeKind, SpaceKind, frames_at)
from synth_cli.bodies import distance
from synth_cli.kinematics.clearance import (COVER_POINTS, NLP_MARGIN_M, SEGMENT_REG_M2,
                                            clearance_rows, keypoint_clearance,
                                            segment_segment_sq)
from synth_cli.symbolic import build_model
from tests.chains import random_chain
from tests.nlp_reference import assert_same_derivatives, reference_solver

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def test_segment_segment_sq_bounds_the_exact_distance_and_finite_differences():
    """The regularized closest points are points of the segments: d <= value <= sqrt(d^2 +
    2 REG) (also for parallel, short and point-like segments); gradient = central FD."""
    rng = np.random.default_rng(5)
    x = ca.SX.sym("x", 12)
    d2 = segment_segment_sq(x[:3], x[3:6], x[6:9], x[9:])
    f = ca.Function("f", [x], [d2, ca.gradient(d2, x)])
    worst = 0.0
    for k in range(600):
        p = rng.uniform(-1, 1, 12)
        if k % 10 == 0:  # parallel
            p[9:] = p[6:9] + 0.7 * (p[3:6] - p[:3])
        if k % 10 == 1:  # a short segment (a link the size objective shrank)
            p[9:] = p[6:9] + rng.uniform(-1e-3, 1e-3, 3)
        if k % 10 == 2:  # a point
            p[3:6] = p[:3]
        value, grad = (np.asarray(v).ravel() for v in f(p))
        exact = distance.segment_segment(p[:3], p[3:6], p[6:9], p[9:])
        assert exact - 1e-12 <= math.sqrt(value[0]) <= math.sqrt(exact**2 + 2 * SEGMENT_REG_M2)
        worst = max(worst, math.sqrt(value[0]) - exact)
        if k % 10 in (0, 1, 2) or exact < 1e-3:
            continue  # kinks: parallel segments, contact
        h = 1e-6
        fd = np.array([(float(f(p + h * e)[0]) - float(f(p - h * e)[0])) / (2 * h)
                       for e in np.eye(12)])
        np.testing.assert_allclose(grad, fd, atol=1e-6)
    assert worst < 1e-4  # in practice far below the bound


def _environment():
    return Environment(
        (Obstacle("box", ShapeKind.BOX, (0.3, 0.2, 0.4), (0.5, 0.3, 0.1), (0.2, -0.1, 0.5)),
         Obstacle("cyl", ShapeKind.CYLINDER, (0.1, 0.5), (-0.4, 0.2, 0.3), (0.3, 0.2, 0.0)),
         Obstacle("ball", ShapeKind.SPHERE, (0.15,), (0.1, -0.6, 0.4))),
        floor_z_m=-1.5, space=InstallationSpace(SpaceKind.CYLINDER, (0.0, 0.0, 0.0),
                                                radius_m=3.0, z_range_m=(-2.0, 2.5)),
        safety_distance_m=0.01)


@pytest.mark.parametrize("seed", range(4))
def test_keypoint_clearance_against_exact_distances(seed):
    """Self pairs, sphere obstacles, floor and space: exact (as squared or linear measures);
    boxes and cylinders: the ball cover is conservative; the Jacobian in (q, rho) equals
    central finite differences."""
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng, n=int(rng.integers(3, 7)))
    settings = BodySettings(link_radius_m=0.03, tool_radius_m=0.02, payload_radius_m=0.05)
    bodies = RobotBodies(chain, settings, (0.0, 0.02, 0.05))
    env = _environment()
    model = build_model(chain)
    q_sym, rho_sym = ca.SX.sym("q", chain.n), ca.SX.sym("rho", chain.n_rho)
    g = keypoint_clearance(bodies, env, *model.fk(q_sym, rho_sym))
    z = ca.vertcat(q_sym, rho_sym)
    f = ca.Function("g", [q_sym, rho_sym], [g, ca.jacobian(g, z)])
    r, s = bodies.radii, env.safety_distance_m + NLP_MARGIN_M
    nb = len(bodies.bodies)
    for _ in range(5):
        q = rng.uniform(-math.pi, math.pi, chain.n)
        gv, jv = f(q, rho)
        gv, jv = np.asarray(gv).ravel(), np.asarray(ca.densify(jv))
        a, b = bodies.endpoints(*frames_at(model, q[None], rho))
        a, b = a[0], b[0]
        k = 0
        for i, j in bodies.self_pairs:
            exact = distance.segment_segment(a[i], b[i], a[j], b[j])
            c = r[i] + r[j] + s
            value = math.sqrt(gv[k] + 1) * c
            assert exact - 1e-9 <= value <= math.sqrt(exact**2 + 2 * SEGMENT_REG_M2) + 1e-9
            k += 1
        for ob in env.obstacles:
            for i in range(nb):
                if ob.kind is ShapeKind.SPHERE:
                    c = r[i] + ob.size_m[0] + s
                    exact = distance.point_segment(ob.centre, a[i], b[i])
                    value = math.sqrt(gv[k] + 1) * c
                    assert exact - 1e-9 <= value <= math.sqrt(exact**2 + SEGMENT_REG_M2) + 1e-9
                    k += 1
                    continue
                scale = r[i] + s + 1e-3
                cover = gv[k:k + COVER_POINTS].min() * scale + s  # a lower bound
                exact = (distance.segment_box(a[i], b[i], ob.rotation, ob.centre,
                                              np.asarray(ob.size_m) / 2)
                         if ob.kind is ShapeKind.BOX else
                         distance.segment_cylinder(a[i], b[i], ob.rotation, ob.centre,
                                                   ob.size_m[0], ob.size_m[1] / 2)) - r[i]
                assert cover <= exact + 1e-6
                k += COVER_POINTS
        for i in bodies.moving:
            for p in (a[i], b[i]):
                assert gv[k] == pytest.approx(p[2] + 1.5 - r[i] - s, abs=1e-9)
                inner = 3.0 - r[i] - s
                assert gv[k + 1] == pytest.approx(1 - (p[0]**2 + p[1]**2) / inner**2,
                                                  abs=1e-9)
                k += 4
        assert k == gv.size
        x0, h = np.concatenate([q, rho]), 1e-6
        fd = np.column_stack([
            (np.asarray(f((x0 + h * e)[:chain.n], (x0 + h * e)[chain.n:])[0]).ravel()
             - np.asarray(f((x0 - h * e)[:chain.n], (x0 - h * e)[chain.n:])[0]).ravel())
            / (2 * h) for e in np.eye(x0.size)])
        rows = np.abs(jv - fd).max(axis=1) > 1e-5 * (1 + np.abs(fd).max(axis=1))
        # kinks (clamping case changes, box edges) are rare at random points
        assert rows.sum() <= max(1, gv.size // 50), np.nonzero(rows)


@pytest.mark.parametrize("seed", range(2))
def test_activation_thresholds_mark_the_rows_within_the_band(seed):
    """clearance_rows' thresholds: g < threshold exactly when the row's exact distance is
    within the band of what the row requires (self pairs, spheres, the floor, the space's
    wall and heights; the ball-cover rows' measure is linear in its own distance)."""
    rng = np.random.default_rng(10 + seed)
    chain, rho = random_chain(rng, n=4)
    bodies = RobotBodies(chain, BodySettings(link_radius_m=0.03), (0.0, 0.0, 0.0))
    env, band = _environment(), 0.3
    model = build_model(chain)
    q_sym, rho_sym = ca.SX.sym("q", chain.n), ca.SX.sym("rho", chain.n_rho)
    g, thr = clearance_rows(bodies, env, *model.fk(q_sym, rho_sym), band)
    f = ca.Function("g", [q_sym, rho_sym], [g])
    r, s = bodies.radii, env.safety_distance_m + NLP_MARGIN_M
    seen = set()
    for _ in range(30):
        q = rng.uniform(-math.pi, math.pi, chain.n)
        gv = np.asarray(f(q, rho)).ravel()
        a, b = (e[0] for e in bodies.endpoints(*frames_at(model, q[None], rho)))
        rows, k = [], 0  # (row, exact distance minus what the row requires)
        for i, j in bodies.self_pairs:
            rows.append((k, distance.segment_segment(a[i], b[i], a[j], b[j]) - r[i] - r[j] - s))
            k += 1
        for ob in env.obstacles:
            for i in range(len(bodies.bodies)):
                if ob.kind is ShapeKind.SPHERE:
                    rows.append((k, distance.point_segment(ob.centre, a[i], b[i]) - r[i]
                                 - ob.size_m[0] - s))
                    k += 1
                else:
                    k += COVER_POINTS
        for i in bodies.moving:
            for p in (a[i], b[i]):
                rows += [(k, p[2] + 1.5 - r[i] - s), (k + 1, 3.0 - r[i] - s - math.hypot(*p[:2])),
                         (k + 2, p[2] + 2.0 - r[i] - s), (k + 3, 2.5 - r[i] - s - p[2])]
                k += 4
        assert k == thr.size == gv.size
        for row, margin in rows:
            if abs(margin - band) > 1e-4:  # the regularization moves values by < 1e-4
                assert (gv[row] < thr[row]) == (margin < band), (row, margin)
                seen.add(bool(margin < band))
    assert seen == {True, False}


def test_nlp_derivatives_with_an_environment():
    """The NLP with the clearance block (self pairs, box, cylinder, sphere, floor, space):
    grad_f, jac_g, Hessian equal CasADi's own derivatives of the same NLP."""
    from synth_cli.kinematics import NominalLinks, examples
    from synth_cli.kinematics.nlp import Loop2Problem
    from synth_cli.task import build_trajectory, load_task
    task = load_task(TASKS / "planar_pick_place.yaml")
    env = Environment((Obstacle("box", ShapeKind.BOX, (0.1, 0.1, 0.1), (0.0, 0.8, 0.0)),
                       Obstacle("cyl", ShapeKind.CYLINDER, (0.05, 0.3), (-0.6, 0.0, 0.0)),
                       Obstacle("ball", ShapeKind.SPHERE, (0.05,), (0.0, -0.7, 0.0))),
                      floor_z_m=-0.5, space=InstallationSpace(SpaceKind.BOX, (0, 0, 0),
                                                              (3.0, 3.0, 2.0)))
    task = dataclasses.replace(task, environment=env, bodies=BodySettings(
        tool_radius_m=0.03, payload_radius_m=0.04))
    problem = Loop2Problem(examples.planar_rrr(), task, build_trajectory(task))
    assert problem.rowfns.n_clearance > 0
    solver, *_ = problem.nlp
    spec, _ = problem._spec
    rng = np.random.default_rng(3)
    ng = solver.size_out("g")[0]
    x = rng.normal(size=problem.nx) * 0.5
    p = np.concatenate([[1.0], NominalLinks().vector(problem.n)])
    lam_g = rng.normal(size=ng)
    assert_same_derivatives(solver, reference_solver(spec), x, p, lam_g,
                            ("nlp_jac_g", "nlp_hess_l"))


def test_full_row_derivatives_are_built_on_first_use():
    """The NLP without rows and the rows' values do not build the Jacobian and Hessian
    functions of every clearance row (rowfns.py `_ClearanceFunctions`); built later, they equal the
    ones made from the same SX at once, bit for bit."""
    from synth_cli.kinematics import examples
    from synth_cli.kinematics.nlp import Loop2Problem
    from synth_cli.task import build_trajectory, load_task
    task = load_task(TASKS / "scara_cell.yaml")
    problem = Loop2Problem(examples.scara_rrpr(), task, build_trajectory(task))
    problem.nlp_free  # noqa: B018
    values = problem.rowfns.clearance_values(np.zeros(problem.nx))
    assert values.numel() == problem.m * problem.rowfns.n_clearance > 0
    loc = problem.rowfns.clearance_functions(None)
    assert "jac" not in loc and "hess" not in loc
    rc, blk, g, _ = problem.rowfns.sx
    z, lam = ca.vertcat(rc, blk), ca.SX.sym("lam", g.numel())
    eager_jac = ca.Function("j", [rc, blk], [g, ca.jacobian(g, z)])
    eager_hess = ca.Function("h", [rc, blk, lam], [ca.triu(ca.hessian(ca.dot(lam, g), z)[0])])
    rng = np.random.default_rng(2)
    for _ in range(3):
        a, b, c = rng.normal(size=rc.numel()), rng.normal(size=blk.numel()), rng.normal(
            size=g.numel())
        for lazy, eager in zip(loc["jac"](a, b), eager_jac(a, b)):
            assert lazy.sparsity() == eager.sparsity()
            np.testing.assert_array_equal(np.asarray(lazy.nonzeros()),
                                          np.asarray(eager.nonzeros()))
        lazy, eager = loc["hess"](a, b, c), eager_hess(a, b, c)
        assert lazy.sparsity() == eager.sparsity()
        np.testing.assert_array_equal(np.asarray(lazy.nonzeros()), np.asarray(eager.nonzeros()))
    assert "jac" in loc and "hess" in loc
