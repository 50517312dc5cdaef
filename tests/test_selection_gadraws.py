"""The GA's compiled draws (selection/gadraws.py) against the numpy calls they replace: the
same numbers and the generator left in the same state, so the GA takes the same path; and
`pareto.nondominated`'s one-objective shortcut against its loop."""

from __future__ import annotations

import numpy as np
import pytest

from synth_cli.selection import ga
from synth_cli.selection.gadraws import Draws, library

pytestmark = pytest.mark.skipif(library() is None, reason="no C compiler for the GA draws")


def _case(seed):
    rs = np.random.default_rng(seed)
    n, p = int(rs.integers(1, 15)), int(rs.integers(1, 130))
    upper = rs.integers(1, 40, size=n)
    upper[rs.random(n) < 0.3] = 1                     # fixed genes: no draw in numpy either
    if seed % 5 == 0:                                 # wide ranges: Lemire's rejections
        upper[:] = rs.integers(1, 2**31 - 1, size=n)
    X = rs.integers(0, upper, size=(p, n))
    pair = []
    for _ in range(2):
        rng = np.random.default_rng(seed + 1000)
        rng.integers(0, 5, size=seed % 3)             # an odd number: a buffered 32-bit half
        pair.append(rng)
    return rs, upper, X, pair


@pytest.mark.parametrize("seed", range(40))
def test_draws_equal_numpy_and_consume_the_same_stream(seed):
    rs, upper, X, (ref, fast) = _case(seed)
    draws = Draws.available(fast, upper)
    rate = float(rs.uniform(0.01, 1.0))
    np.testing.assert_array_equal(draws.mutate(X, rate), ga._mutate(X, upper, rate, ref))
    assert fast.bit_generator.state == ref.bit_generator.state
    kids = draws.offspring(X, rate, 0.9)
    np.testing.assert_array_equal(kids, ga._offspring_numpy(X, upper, rate, 0.9, ref))
    assert fast.bit_generator.state == ref.bit_generator.state
    dup = rs.random(X.shape[0]) < 0.4
    dup[int(rs.integers(0, X.shape[0]))] = True
    a, b = kids.copy(), kids.copy()
    draws.remutate(a, dup, rate)
    ga._remutate_numpy(b, dup, upper, rate, ref)
    np.testing.assert_array_equal(a, b)
    assert fast.bit_generator.state == ref.bit_generator.state
    assert (a[~dup] == kids[~dup]).all()
    assert (a[dup] != kids[dup]).any() or upper.max() == 1   # forced genes change


@pytest.mark.parametrize("seed", range(20))
def test_duplicates_equal_the_set_logic(seed):
    rs = np.random.default_rng(seed)
    upper = rs.integers(1, 4, size=int(rs.integers(1, 8)))  # few designs: many duplicates
    X = rs.integers(0, upper, size=(int(rs.integers(1, 130)), upper.size))
    kids = rs.integers(0, upper, size=(int(rs.integers(1, 130)), upper.size))
    kids = np.vstack([kids, X[:1], kids[:1]])         # at least one of each kind
    got = Draws.available(rs, upper).duplicates(X, kids)
    want = ga._duplicates_numpy(set(ga._keys(X)), kids)
    np.testing.assert_array_equal(got, want)
    assert want[-2:].all()


def test_out_of_range_bounds_stay_on_numpy():
    rng = np.random.default_rng(0)
    assert Draws.available(rng, np.array([3, 0, 2])) is None
    assert Draws.available(rng, np.array([3, 2**31])) is None


@pytest.mark.parametrize("seed", range(4))
def test_ga_path_is_the_same_compiled_or_not(seed):
    upper = np.array([15, 39, 15, 39, 3, 8, 5, 8, 5, 1])
    w = np.random.default_rng(seed).uniform(0.5, 2, upper.size)

    def evaluate(X):                                  # duplicates are frequent: few optima
        f = np.round((X * w).sum(axis=1) / 4) + 0.1 * (X[:, 0] % 3)
        return f, np.maximum(0, 20 - (X[:, 1] + X[:, 3])) * 0.01

    runs = []
    for compiled in (True, False):
        rng = np.random.default_rng(seed + 7)
        runs.append((ga.run_ga(evaluate, upper, rng, population=50, generations=60,
                               stall_generations=15, compiled=compiled),
                     rng.bit_generator.state))
    (a, sa), (b, sb) = runs
    assert (a.generations, a.n_evaluations, a.history) == (b.generations, b.n_evaluations,
                                                           b.history)
    np.testing.assert_array_equal(a.X, b.X)
    assert sa == sb


def _nondominated_loop(F):
    """pareto.nondominated as first written (the loop over the rows, any number of objectives)."""
    F = np.asarray(F, dtype=float)
    keep = np.ones(len(F), dtype=bool)
    for i in range(len(F)):
        dominated = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
        keep[i] = not dominated.any()
    return keep


@pytest.mark.parametrize("seed", range(10))
def test_one_objective_front_equals_the_loop(seed):
    from synth_cli.pareto import nondominated

    rs = np.random.default_rng(seed)
    for _ in range(50):
        n = int(rs.integers(1, 40))
        F = rs.integers(0, 5, size=(n, 1)).astype(float)      # ties
        for value, share in ((np.nan, 0.2), (np.inf, 0.1), (-np.inf, 0.05)):
            F[rs.random(n) < share] = value
        if rs.random() < 0.1:
            F[:] = np.nan
        np.testing.assert_array_equal(nondominated(F), _nondominated_loop(F))


@pytest.mark.parametrize("seed", range(10))
def test_dedupe_equals_the_duplicate_loop(seed):
    rs, upper, X, (ref, fast) = _case(seed)
    upper = np.minimum(upper, 3)                      # few designs: duplicates, 5 rounds
    X = np.minimum(X, upper - 1)
    kids = np.vstack([X[::2], X[:3]])                 # duplicates of the population
    a, b = kids.copy(), kids.copy()
    Draws.available(fast, upper).dedupe(X, a, 0.3)
    seen = set(ga._keys(X))
    for _ in range(5):
        dup = ga._duplicates_numpy(seen, b)
        if not dup.any():
            break
        ga._remutate_numpy(b, dup, upper, 0.3, ref)
    np.testing.assert_array_equal(a, b)
    assert fast.bit_generator.state == ref.bit_generator.state
