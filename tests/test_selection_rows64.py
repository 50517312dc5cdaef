"""Loop 3's compiled float64 passes over the torque array (`kernel.loop3_rows64`, the
reported evaluations) against the numpy passes they replace: the same bits."""

from __future__ import annotations

import numpy as np
import pytest

from chains import random_chain
from synth_cli.catalog import load_catalogs
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection import Payload, SelectionSettings, design_problem
from synth_cli.selection.settings import Accuracy
from synth_cli.selection.evaluate import PopulationEvaluator
from synth_cli.selection.kernel import kernel

pytestmark = pytest.mark.skipif(kernel() is None, reason="no C compiler for the kernel")


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def _problem(cat, seed, objectives, accuracy=None):
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng, int(rng.integers(2, 7)))
    n_t = int(rng.integers(40, 200))
    q = rng.uniform(-2, 2, size=(n_t, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    qd[::4] = 0.0                                   # rest samples: doubled rows, padding
    qd[rng.integers(0, n_t, 7), 0] = 0.0
    stack = compute_stack(chain, rho, q, qd, qdd, [0, 0, -9.81], t=np.linspace(0, 2, n_t))
    st = SelectionSettings(objectives=objectives, accuracy=accuracy)   # float64
    return design_problem(stack, cat, Payload(1.5, com_m=(0.0, 0.01, 0.03)), st), rng


@pytest.mark.parametrize("seed", range(8))
def test_float64_passes_equal_numpy_bit_for_bit(cat, seed, monkeypatch):
    pr, rng = _problem(cat, seed, "mass,energy" if seed % 2 else "mass",
                       Accuracy(max_deviation_m=1e-3) if seed % 4 == 3 else None)
    assert pr.evaluate.dtype == np.float64 and pr.evaluate._rows64() is not None
    pops = [rng.integers(0, pr.space.upper, size=(p, pr.space.n_genes))
            for p in (100, 2, 3, 17, 128, 129, 300, 1)]
    fast = [pr.evaluate(X) for X in pops]
    monkeypatch.setattr(PopulationEvaluator, "_rows64", lambda self: None)
    for X, a in zip(pops, fast):
        b = pr.evaluate(X)
        np.testing.assert_array_equal(a.G, b.G)
        np.testing.assert_array_equal(a.mass_kg, b.mass_kg)
        if a.energy_j is not None:
            np.testing.assert_array_equal(a.energy_j, b.energy_j)
        if a.deflection_m is not None:
            np.testing.assert_array_equal(a.deflection_m, b.deflection_m)
