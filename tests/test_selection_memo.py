"""Loop 3's remembered compiled passes (selection/memo.py, `PopulationEvaluator(memo=True)`)
against the passes without memo: the same evaluations to the bit, whatever the designs
repeat, while the tables grow and after they are emptied."""

from __future__ import annotations

import numpy as np
import pytest

from chains import random_chain
from synth_cli.catalog import load_catalogs
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection import Payload, SelectionSettings, design_problem, select_drivetrain
from synth_cli.selection import memo as memo_module
from synth_cli.selection.memo import memo_kernel

pytestmark = pytest.mark.skipif(memo_kernel() is None, reason="no C compiler for the kernel")
PAYLOAD = Payload(2.0, com_m=(0.01, 0.0, 0.02))


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def _problems(cat, seed, objectives):
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng, int(rng.integers(2, 6)))
    n_t = 120
    q = rng.uniform(-2, 2, size=(n_t, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    qd[::4] = 0.0                                   # rest samples: doubled rows
    qd[rng.integers(0, n_t, 7), 0] = 0.0
    stack = compute_stack(chain, rho, q, qd, qdd, [0, 0, -9.81], t=np.linspace(0, 2, n_t))
    st = SelectionSettings(objectives=objectives, dtype="float32")
    return (design_problem(stack, cat, PAYLOAD, st),
            design_problem(stack, cat, PAYLOAD, st, memo=True), rng)


def _assert_same(a, b):
    np.testing.assert_array_equal(a.G, b.G)
    np.testing.assert_array_equal(a.mass_kg, b.mass_kg)
    if a.energy_j is None:
        assert b.energy_j is None
    else:
        np.testing.assert_array_equal(a.energy_j, b.energy_j)


@pytest.mark.parametrize("seed", range(8))
def test_remembered_passes_equal_the_passes(cat, seed):
    plain, memo, rng = _problems(cat, seed, "mass,energy" if seed % 2 else "mass")
    assert memo.evaluate.memo and not plain.evaluate.memo and memo.evaluate.stress
    base = rng.integers(0, plain.space.upper, size=(70, plain.space.n_genes))
    for size in (70, 1, 33, 16, 70, 17, 64, 2, 70):   # GA-like: most genes repeat
        X = base[rng.permutation(70)[:size]].copy()
        hit = rng.random(X.shape) < 0.15
        X[hit] = rng.integers(0, plain.space.upper, size=X.shape)[hit]
        _assert_same(plain.evaluate(X), memo.evaluate(X))
    gb = memo.evaluate._ga_block
    counts = [m.struct.count for m in gb.torque.memos + gb.stress.memos]
    # new keys only (fewer than the designs seen); past the first table size of 256
    assert max(counts) > 256 and min(counts) < 360


def test_emptied_tables_still_give_the_same_values(cat, monkeypatch):
    monkeypatch.setattr(memo_module, "MEMO_ENTRIES", 150)
    plain, memo, rng = _problems(cat, 11, "mass")
    for _ in range(6):
        X = rng.integers(0, plain.space.upper, size=(100, plain.space.n_genes))
        X[50:] = X[:50]                              # repeats inside one block
        _assert_same(plain.evaluate(X), memo.evaluate(X))
        assert max(m.struct.count for m in memo.evaluate._ga_block.torque.memos) <= 150


def test_the_ga_remembers_and_takes_the_same_path(cat, monkeypatch):
    import synth_cli.selection.select as select

    real, asked = select.design_problem, []
    settings = SelectionSettings(population=30, generations=15)
    results = []
    for flag in (True, False):
        def spy(*a, memo=False, **k):
            asked.append(memo)
            return real(*a, memo=flag, **k)
        monkeypatch.setattr(select, "design_problem", spy)
        rng = np.random.default_rng(5)
        res = select_drivetrain(_stack(), cat, PAYLOAD, rng, settings)
        results.append((res, rng.bit_generator.state))
    assert asked == [True, True]                     # select_drivetrain asks for the memo
    (a, sa), (b, sb) = results
    np.testing.assert_array_equal(a.population, b.population)
    assert a.history == b.history and a.closest == b.closest and sa == sb


def _stack():
    rng = np.random.default_rng(21)
    chain, rho = random_chain(rng, 3)
    n_t = 100
    q = rng.uniform(-2, 2, size=(n_t, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    return compute_stack(chain, rho, q, qd, qdd, [0, 0, -9.81], t=np.linspace(0, 2, n_t))
