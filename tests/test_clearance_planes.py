"""The separating planes of the active self-collision pairs (kinematics/separation.py): their
feasible set against the exact segment distance (synth_cli.bodies.distance, which equals
Coal: test_bodies_coal.py), their derivatives against central finite differences, and the
NLP that carries them against CasADi's own derivatives."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np

from synth_cli.bodies import BodySettings, Environment, Obstacle, ShapeKind, distance
from synth_cli.kinematics import NominalLinks, examples
from synth_cli.kinematics.separation import (PLANE_SLACK_M, box_corners, plane_rows,
                                             plane_start)
from synth_cli.task import build_trajectory, load_task
from tests.nlp_reference import assert_same_derivatives, reference_solver

TASKS = Path(__file__).resolve().parent.parent / "tasks"
RADII = np.array([0.03, 0.05])
SAFETY = 0.02


def _pair(rng, k):
    p = rng.uniform(-0.5, 0.5, (2, 2, 3))  # (body, end, xyz)
    if k % 5 == 0:  # parallel
        p[1, 1] = p[1, 0] + 0.6 * (p[0, 1] - p[0, 0])
    if k % 5 == 1:  # crossing or nearly: distance near zero
        mid = (p[0, 0] + p[0, 1]) / 2
        p[1, 1] = 2 * mid - p[1, 0] + rng.normal(scale=1e-3, size=3)
    if k % 5 == 2:  # a point-like segment
        p[1, 1] = p[1, 0] + rng.uniform(-1e-4, 1e-4, 3)
    return p


def _rows_function(unit=("self", 0, 1)):
    ends = ca.SX.sym("e", 12)
    w = ca.SX.sym("w", 4)
    bodies = [(ends[:3], ends[3:6]), (ends[6:9], ends[9:])]
    g = plane_rows(bodies, [unit], RADII, SAFETY, w)
    return ends, w, g


def test_plane_feasible_exactly_where_the_segments_clear():
    """For fixed segments the rows are linear in (n, c) and |n| <= 1 is a ball, so
    max t s.t. every row but the norm >= t is a convex problem: IPOPT finds its optimum,
    which is half the exact distance minus the radii and the required gap, so the rows
    are feasible exactly when the segments clear (the initial plane from the closest points
    attains it where the segments are apart); 60 random pairs, parallel, crossing and
    point-like ones among them, both signs."""
    ends, w, g = _rows_function()
    t = ca.SX.sym("t")
    need = RADII.sum() + SAFETY + PLANE_SLACK_M
    rng = np.random.default_rng(7)
    signs = set()
    nlp = {"x": ca.vertcat(w, t), "f": -t, "g": ca.vertcat(g[:4] - t, g[4]), "p": ends}
    solver = ca.nlpsol("s", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": False,
                                           "ipopt.sb": "yes", "ipopt.tol": 1e-12})
    for k in range(60):
        p = _pair(rng, k)
        exact = float(distance.segment_segment(*p[0], *p[1]))
        pe = np.concatenate([p[0, 0], p[0, 1], p[1, 0], p[1, 1]])
        w0 = plane_start(p[:, 0][None], p[:, 1][None], [("self", 0, 1)], RADII, SAFETY)[0]
        sol = solver(x0=np.r_[w0, 0.0], p=pe, lbg=0, ubg=np.inf)
        best = float(sol["x"][4])
        assert abs(best - (exact - need) / 2) < 1e-7, (k, best, exact)
        signs.add(exact > need)
        g0 = np.asarray(ca.Function("g", [ends, w], [g])(pe, w0)).ravel()
        assert abs(g0[4]) < 1e-12  # |n| = 1
        if exact > 1e-6:
            # each segment's nearer end has the slack, the other end at least as much
            np.testing.assert_allclose([g0[:2].min(), g0[2:4].min()], (exact - need) / 2,
                                       atol=1e-12)
    assert signs == {True, False}


def test_box_plane_feasible_exactly_where_the_segment_clears_the_box():
    """A body against a box obstacle (the box's corners, radius 0): the largest t with every
    row but the norm >= t is half the exact segment-box distance (synth_cli.bodies.distance,
    0 where they intersect) minus the radius and the required gap; 60 random segments
    against a rotated box, some crossing it, both signs; the initial plane (closest points
    along the segment) is a unit normal."""
    ob = Obstacle("crate", ShapeKind.BOX, (0.3, 0.2, 0.4), (0.1, -0.1, 0.2), (0.3, -0.2, 0.5))
    unit = ("box", 0, ob)
    ends, w, g = _rows_function(unit)
    t = ca.SX.sym("t")
    need = RADII[0] + SAFETY + PLANE_SLACK_M
    nlp = {"x": ca.vertcat(w, t), "f": -t, "g": ca.vertcat(g[:10] - t, g[10]), "p": ends}
    solver = ca.nlpsol("s", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": False,
                                           "ipopt.sb": "yes", "ipopt.tol": 1e-12})
    rng = np.random.default_rng(8)
    rot, half = ob.rotation, np.asarray(ob.size_m) / 2
    signs = set()
    for k in range(60):
        p = rng.uniform(-0.6, 0.6, (2, 2, 3)) + ob.centre
        exact = max(float(distance.segment_box(p[0, 0], p[0, 1], rot, ob.centre, half)), 0)
        pe = np.concatenate([p[0, 0], p[0, 1], p[1, 0], p[1, 1]])
        w0 = plane_start(p[:, 0][None], p[:, 1][None], [unit], RADII, SAFETY)[0]
        assert abs(np.linalg.norm(w0[:3]) - 1) < 1e-12
        sol = solver(x0=np.r_[w0, 0.0], p=pe, lbg=0, ubg=np.inf)
        best = float(sol["x"][4])
        assert abs(best - (exact - need) / 2) < 1e-7, (k, best, exact)
        signs.add(exact > need)
    assert signs == {True, False}
    corners = box_corners(ob)
    assert np.allclose(np.abs((corners - ob.centre) @ rot), half)


def test_plane_rows_derivatives_against_finite_differences():
    """Jacobian (in the endpoints and (n, c)) and the Hessian of a weighted sum against
    central differences of the rows and of the Jacobian (a pair of bodies, a body and a
    box)."""
    ob = Obstacle("crate", ShapeKind.BOX, (0.3, 0.2, 0.4), (0.1, -0.1, 0.2), (0.3, -0.2, 0.5))
    for unit in (("self", 0, 1), ("box", 1, ob)):
        _derivatives(*_rows_function(unit))


def _derivatives(ends, w, g):
    z = ca.vertcat(ends, w)
    lam = ca.SX.sym("lam", g.numel())
    f = ca.Function("f", [z, lam], [g, ca.jacobian(g, z), ca.hessian(ca.dot(lam, g), z)[0]])
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(10):
        x, mult = rng.normal(size=16), rng.normal(size=g.numel())
        _, jac, hess = (np.array(v.full()) for v in f(x, mult))
        fd = np.stack([(np.asarray(f(x + h * e, mult)[0]) - np.asarray(f(x - h * e, mult)[0]))
                       .ravel() / (2 * h) for e in np.eye(16)], axis=1)
        np.testing.assert_allclose(jac, fd, atol=1e-7)
        fd2 = np.stack([(mult @ np.array(f(x + h * e, mult)[1].full())
                         - mult @ np.array(f(x - h * e, mult)[1].full())) / (2 * h)
                        for e in np.eye(16)], axis=1)
        np.testing.assert_allclose(hess, fd2, atol=1e-6)


def test_nlp_with_planes_derivatives_and_layout():
    """The NLP with every pair of bodies and every body against the box as planes
    (`nlp_rows`, a sphere obstacle's rows as rows): jac_g and the Hessian equal CasADi's
    own derivatives of the same NLP; its x is the NLP's x followed by 4 variables per pair
    and keypoint."""
    from synth_cli.kinematics.nlp import Loop2Problem
    task = load_task(TASKS / "planar_pick_place.yaml")
    env = Environment((Obstacle("box", ShapeKind.BOX, (0.1, 0.1, 0.1), (0.0, 0.8, 0.0)),
                       Obstacle("ball", ShapeKind.SPHERE, (0.05,), (0.0, -0.7, 0.0))))
    task = dataclasses.replace(task, environment=env,
                               bodies=BodySettings(link_radius_m=0.02))
    problem = Loop2Problem(examples.planar_rrr(), task, build_trajectory(task))
    units = problem.rowfns.plane_units
    kinds = [u[0] for u in units]
    assert "self" in kinds and "box" in kinds
    cols = tuple(range(problem.rowfns.n_clearance))
    solver, lbg, ubg, planes = problem.nlp_rows(cols)
    assert planes == tuple(range(len(units)))
    rows = tuple(c for c in cols if problem.rowfns.plane_unit_of_row[c] < 0)
    assert rows and all("ball" in problem.rowfns.clearance_labels[c][1] for c in rows)
    nw = 4 * len(units) * problem.m
    assert solver.size_in("x0")[0] == problem.nx + nw
    assert solver.size_out("g")[0] == lbg.size == ubg.size
    spec, _ = problem._specs[(rows, planes)]
    rng = np.random.default_rng(4)
    x = rng.normal(size=problem.nx) * 0.5
    x = np.concatenate([x, problem.rowfns.plane_x0(x, planes)])
    assert x.size == problem.nx + nw
    p = np.concatenate([[1.0], NominalLinks().vector(problem.n)])
    lam_g = rng.normal(size=lbg.size)
    assert_same_derivatives(solver, reference_solver(spec), x, p, lam_g)
