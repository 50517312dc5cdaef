"""The GA against exhaustive enumeration on a small catalog (4 374 designs, 27 feasible)."""

from __future__ import annotations

import numpy as np
import pytest

from loop3_cases import sine_trajectory
from synth_cli.catalog import load_catalogs
from synth_cli.regressors import regressor_stack
from synth_cli.robots import reference_chain
from synth_cli.selection import (Payload, SelectionSettings, design_problem, exhaustive_optimum,
                                 select_drivetrain)

G = np.array([0.0, 0.0, -9.81])


@pytest.fixture(scope="module")
def case():
    chain = reference_chain("scara")
    t, q, qd, qdd = sine_trajectory(4, 300, [1.2, 1.5, 0.08, 2.0], offset=[0, 0, 0.1, 0])
    stack = regressor_stack(chain, chain.rho_vector(), q, qd, qdd, G, t, cache=False)
    full = load_catalogs()
    small = full.subset(motors=[full.motors[i].name for i in (4, 7, 12)],
                        gears=[full.gears[i].name for i in (2, 20, 23)],
                        linear_drives=[full.linear_drives[i].name for i in (0, 3)],
                        outer_diameters_m=[0.03], wall_thicknesses_m=[0.002])
    return stack, small


def test_ga_finds_the_exhaustive_optimum(case):
    stack, small = case
    settings = SelectionSettings(population=20, generations=40, stall_generations=15)
    problem = design_problem(stack, small, Payload(2.0), settings)
    best_f, best_x, n_feasible, total = exhaustive_optimum(problem)
    assert total == 4374 and 0 < n_feasible < total / 50       # a hard, constrained case
    hits = 0
    for seed in range(10):
        res = select_drivetrain(stack, small, Payload(2.0), np.random.default_rng(seed), settings)
        assert res.best is not None and res.best.mass_kg >= best_f - 1e-12
        assert res.n_evaluations < total / 3
        hits += abs(res.best.mass_kg - best_f) <= 1e-9 * best_f
    assert hits >= 9
