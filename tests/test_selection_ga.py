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


def test_ga_in_float32_reports_float64_values_and_keeps_the_optimum(case):
    """The GA evaluates in float32 by default (SelectionSettings.ga_dtype); everything it
    reports is the float64 evaluation of its genomes, and on this case it finds the same
    designs as a GA evaluating in float64."""
    import synth_cli.selection.select as select

    stack, small = case
    base = dict(population=20, generations=40, stall_generations=15)
    exact = design_problem(stack, small, Payload(2.0), SelectionSettings(**base))
    dtypes, real = [], select.run_ga

    def spy(evaluate, *a, **k):
        dtypes.append(evaluate.__self__.evaluate.dtype)
        return real(evaluate, *a, **k)
    select.run_ga = spy
    try:
        for ga_dtype in ("float32", "float64"):
            select_drivetrain(stack, small, Payload(2.0), np.random.default_rng(0),
                              SelectionSettings(**{**base, "generations": 2}, ga_dtype=ga_dtype))
    finally:
        select.run_ga = real
    assert dtypes == [np.float32, np.float64]
    for seed in range(4):
        fast = select_drivetrain(stack, small, Payload(2.0), np.random.default_rng(seed),
                                 SelectionSettings(**base))
        slow = select_drivetrain(stack, small, Payload(2.0), np.random.default_rng(seed),
                                 SelectionSettings(**base, ga_dtype="float64"))
        assert fast.best is not None and fast.best.genome == slow.best.genome
        ref = exact.describe([fast.best.genome])[0]
        assert fast.best.mass_kg == ref.mass_kg
        got = np.array([v for _, v in fast.best.constraints])
        want = np.array([v for _, v in ref.constraints])
        # float64 (a block of other size sums in another order: ulps), not float32 (~1e-7)
        assert np.allclose(got + 1, want + 1, rtol=1e-13, atol=0)
        f32 = design_problem(stack, small, Payload(2.0),
                             SelectionSettings(**base, dtype="float32"))
        g32 = f32.evaluate(np.array([fast.best.genome])).G[0]
        assert not np.allclose(g32 + 1, want + 1, rtol=1e-13, atol=0)


def _mutate_reference(X, upper, rate, rng):
    """ga._mutate as first written (masked copies, rng.choice): the same draws, the same X."""
    X = X.copy()
    hit = rng.random(X.shape) < rate
    step = rng.random(X.shape) < 0.5
    reset = rng.integers(0, upper, size=X.shape)
    walk = np.clip(X + rng.choice(np.array([-1, 1]), size=X.shape), 0, upper - 1)
    X[hit & ~step] = reset[hit & ~step]
    X[hit & step] = walk[hit & step]
    return X


@pytest.mark.parametrize("seed", range(8))
def test_mutation_and_keys_equal_the_reference(seed):
    from synth_cli.selection.ga import _keys, _mutate

    rng = np.random.default_rng(seed)
    upper = rng.integers(1, 40, size=int(rng.integers(2, 20)))
    X = rng.integers(0, upper, size=(int(rng.integers(1, 150)), upper.size))
    rate = float(rng.uniform(0.05, 1.0))
    a, b = np.random.default_rng(seed + 100), np.random.default_rng(seed + 100)
    got, ref = _mutate(X, upper, rate, a), _mutate_reference(X, upper, rate, b)
    np.testing.assert_array_equal(got, ref)
    assert got.dtype == ref.dtype and (got != X).any()
    assert a.bit_generator.state == b.bit_generator.state      # the same stream consumed
    assert _keys(X) == [row.tobytes() for row in X]
