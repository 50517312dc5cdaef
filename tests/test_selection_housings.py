"""Loop 3's clearance rows with drive bodies (selection/clearance.py): the drive housings'
radii (and lengths beyond loop 2's) are constrained like the tubes', so every design the rows
accept clears every checked pair by the safety distance with its real sizes, by brute force
(synth's exact distances, every sample, every design of a small catalog) and Coal; without
the housing rows the mass optimum puts a large housing through the floor, the installation
space's top and an obstacle."""

from __future__ import annotations

import copy
import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from loop3_cases import catalogs, gear, linear, motor, sine_trajectory
from synth_cli.bodies import (BodySettings, Environment, InstallationSpace, Obstacle,
                              RobotBodies, ShapeKind, SpaceKind, frames_at, radius_budgets)
from synth_cli.pipeline.bodies import selected_sizes
from synth_cli.regressors import regressor_stack
from synth_cli.robots import reference_chain
from synth_cli.selection import SelectionSettings, design_problem
from synth_cli.selection.clearance import radius_limits
from synth_cli.selection.exhaustive import enumerate_designs
from synth_cli.selection.select import exhaustive_optimum
from synth_cli.symbolic import build_model

SAFETY = 0.01
NOMINAL = BodySettings(link_radius_m=0.01, drive_radius_m=0.02, drive_length_m=0.05)
# the SCARA's drive axes are vertical: drive 2 (z 0.375..0.425) over the floor at 0.3, drive 4
# (top up to 0.625) under the space's top at 0.7, drive 1 (top 0.425) under a ball at 0.53
ENV = Environment(obstacles=(Obstacle("ball", ShapeKind.SPHERE, (0.03,), (0.0, 0.0, 0.53)),),
                  floor_z_m=0.3,
                  space=InstallationSpace(SpaceKind.BOX, (0.2, 0.0, 0.45), (1.8, 1.8, 0.5)),
                  safety_distance_m=SAFETY)


def _catalog():
    """A small motor of exactly the nominal drive length (its envelope equals the nominal
    capsule's length, where the row is exact) and a lighter one with a large housing."""
    small = dataclasses.replace(motor("small", rated=5.0, peak=15.0, mass=0.8),
                                diameter_m=0.04, length_m=0.05)
    big = dataclasses.replace(motor("big", rated=5.0, peak=15.0, mass=0.3),
                              diameter_m=0.1, length_m=0.12)
    gears = (dataclasses.replace(gear("short", mass=0.2), diameter_m=0.04, length_m=0.03),
             dataclasses.replace(gear("long", mass=0.3), diameter_m=0.03, length_m=0.05))
    drive = dataclasses.replace(linear("screw", mass=0.5), diameter_m=0.04, length_m=0.05)
    return catalogs((small, big), gears, (drive,), od=(0.02, 0.03), wall=(0.002,))


@pytest.fixture(scope="module")
def case():
    chain = reference_chain("scara")
    rho = np.array(chain.rho_vector())
    t, q, qd, qdd = sine_trajectory(4, 60, [0.8, 0.8, 0.05, 0.8], phase=np.arange(4))
    bodies = RobotBodies(chain, NOMINAL)
    model = build_model(chain)
    a, b = bodies.endpoints(*frames_at(model, q, rho))
    cl = bodies.clearances(a, b, ENV)
    assert cl.values.min() >= SAFETY  # loop 2's candidate clears with the nominal bodies
    budgets = radius_budgets(bodies, cl, SAFETY, (a, b), ENV)  # measured by housing length
    at_one_length = radius_budgets(bodies, cl, SAFETY)          # the fallback rows
    radii = dict(zip(bodies.names, bodies.radii))
    stack = regressor_stack(chain, rho, q, qd, qdd, np.array([0.0, 0.0, -9.81]), t,
                            cache=False)
    settings = SelectionSettings(population=16, generations=5, stress=False)
    problem = design_problem(stack, _catalog(), 0.5, settings, budgets=budgets, radii=radii)
    fallback = design_problem(stack, _catalog(), 0.5, settings, budgets=at_one_length,
                              radii=radii)
    return SimpleNamespace(chain=chain, rho=rho, q=q, model=model, budgets=budgets,
                           radii=radii, problem=problem, fallback=fallback, labels=cl.labels)


def _real(case, genome):
    """Clearances (S, K) of the design with its real sizes on every sample."""
    sizes = selected_sizes(SimpleNamespace(bodies=NOMINAL), case.problem.space, genome)
    bodies = RobotBodies(case.chain, dataclasses.replace(NOMINAL, sizes_m=sizes))
    a, b = bodies.endpoints(*frames_at(case.model, case.q, case.rho))
    cl = bodies.clearances(a, b, ENV)
    assert cl.labels == case.labels
    return cl.values, sizes


def _rows(case, evaluation):
    cols = [k for k, name in enumerate(evaluation.names) if name.startswith("clearance:")]
    return evaluation.G[:, cols], [evaluation.names[k] for k in cols]


def test_the_rows_cover_the_housings_against_floor_space_and_obstacles(case):
    e = case.problem.evaluate(enumerate_designs(case.problem.space.upper, 0, 4))
    _, names = _rows(case, e)
    for body, other in (("drive2", "floor"), ("drive4", "installation space"),
                        ("drive1", "obstacle ball"), ("drive3", "floor"), ("link0", "drive3")):
        assert f"clearance:{body}/{other}" in names, (body, other, names)
    assert "clearance:drive1/floor" not in names  # drive 1 is on the base


def test_the_rows_are_the_real_clearances(case):
    """Brute force over every design: each row with a drive is the design's real smallest
    clearance of its pair (its real sizes, every sample): G = (r_a + r_b) / budget - 1 with
    budget = that clearance + r_a + r_b - safety; so all rows <= 0 iff every such pair clears."""
    space = case.problem.space
    X = enumerate_designs(space.upper, 0, int(np.prod(space.upper)))
    g, names = _rows(case, case.problem.evaluate(X))
    index = {f"clearance:{b}/{o}": k for k, (b, o) in enumerate(case.labels)}
    accepted = rejected = compared = 0
    for p in range(0, len(X), 3):  # every third design (all drive combinations occur)
        real, sizes = _real(case, X[p])
        size = {name: r for name, r, _ in sizes}
        low = real.min(axis=0)
        for r, name in enumerate(names):
            k = index[name]
            body, other = case.labels[k]
            if not (body.startswith("drive") or other.startswith("drive")):
                continue
            total = sum(size.get(x, case.radii.get(x, 0.0)) for x in (body, other))
            budget = low[k] + total - SAFETY
            assert g[p, r] == pytest.approx(total / max(budget, 1e-9) - 1, rel=1e-9,
                                            abs=1e-9), (name, X[p])
            compared += 1
        accepted += bool((g[p] <= 0).all())
        rejected += bool((g[p] > 0).any() and (low < SAFETY).any())
        if (g[p] <= 0).all():
            assert low.min() >= SAFETY - 1e-9, X[p]
    assert accepted and rejected and compared


def test_budgets_at_one_length_are_conservative(case):
    """Without the measured axis segments a drive row uses the budget at loop 2's length
    minus the housing's extension beyond it: it never accepts a colliding design, and it is
    exact where the housing has loop 2's length."""
    space = case.fallback.space
    X = enumerate_designs(space.upper, 0, int(np.prod(space.upper)))
    g, names = _rows(case, case.fallback.evaluate(X))
    index = {f"clearance:{b}/{o}": k for k, (b, o) in enumerate(case.labels)}
    budget = {f"clearance:{b.body}/{b.against}": b.max_radius_sum_m for b in case.budgets}
    _, length = space.housings(X)
    exact = 0
    for p in range(0, len(X), 5):
        low = _real(case, X[p])[0].min(axis=0)
        for r, name in enumerate(names):
            k = index[name]
            if g[p, r] <= 0:
                assert low[k] >= SAFETY - 1e-9, (name, X[p], low[k])
            drives = [int(s[5:]) - 1 for s in case.labels[k] if s.startswith("drive")]
            if drives and all(abs(length[j, p] - 0.05) < 1e-12 for j in drives):
                assert low[k] == pytest.approx(SAFETY - g[p, r] * budget[name], abs=1e-9)
                exact += 1
    assert exact


def test_without_the_housing_rows_the_optimum_collides(case):
    """The mass optimum with the rows clears by the safety distance (brute force and Coal);
    the tubes-only rows (synth before the housing rows) accept the lighter large housings,
    which cross the floor, the space's top and the ball."""
    from test_bodies_coal import capsule, coal_distance

    best_f, best, _, _ = exhaustive_optimum(case.problem)
    assert best is not None
    real, sizes = _real(case, best)
    assert real.min() >= SAFETY - 1e-9
    motors = [case.problem.space.catalogs.motors[best[2 * j]].name for j in range(4)]
    assert motors[0] == motors[1] == motors[3] == "small", motors  # the rows decide
    # Coal: the drives against the floor (a half-space) with their real sizes
    import coal
    size = {name: (r, length) for name, r, length in sizes}
    floor = coal.Halfspace(np.array([0.0, 0.0, 1.0]), ENV.floor_z_m)
    frames, _ = frames_at(case.model, case.q, case.rho)
    for j in (2, 3, 4):
        r, length = size[f"drive{j}"]
        for s in range(0, len(case.q), 5):
            f = frames[s, j]
            a, b = f[:3, 3] - f[:3, 2] * length / 2, f[:3, 3] + f[:3, 2] * length / 2
            assert coal_distance(*capsule(a, b, r), floor, coal.Transform3s()) >= SAFETY - 1e-6

    old = copy.copy(case.problem.evaluate)
    old.radius_limits = radius_limits(case.budgets, case.radii,
                                      case.problem.space.tube_links)  # no drive rows
    old.names = tuple(n for n in old.names if not n.startswith("clearance:")) + \
        old.radius_limits.names
    problem = dataclasses.replace(case.problem, evaluate=old)
    assert not any(n.startswith("clearance:drive") for n in old.names)
    old_f, old_best, _, _ = exhaustive_optimum(problem)
    assert old_f < best_f
    real, _ = _real(case, old_best)
    low = dict(zip(case.labels, real.min(axis=0)))
    for pair in (("drive2", "floor"), ("drive4", "installation space"),
                 ("drive1", "obstacle ball")):
        assert low[pair] < 0, (pair, low[pair])  # the housing penetrates
