"""Loop 3's compiled float32 passes (selection/kernel.py) against the numpy path they replace
(bit for bit: the GA must take the same path) and against plain float64 loops."""

from __future__ import annotations

import numpy as np
import pytest

from chains import random_chain
from loop3_cases import sine_trajectory
from synth_cli.catalog import load_catalogs
from synth_cli.regressors import regressor_stack
from synth_cli.regressors.stack import compute_stack
from synth_cli.robots import reference_chain
from synth_cli.selection import Payload, SelectionSettings, design_problem, select_drivetrain
from synth_cli.selection.evaluate import PopulationEvaluator
from synth_cli.selection.evaluate import ONE_CONTRACTION, _quadratic_path
from synth_cli.selection.kernel import (StressRows, TorqueRows, kernel, quadratic_forms,
                                       stress_pass, torque_pass)

pytestmark = pytest.mark.skipif(kernel() is None, reason="no C compiler for the kernel")
PAYLOAD = Payload(2.0, com_m=(0.01, 0.0, 0.02))


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def _numpy_only(monkeypatch):
    monkeypatch.setattr(PopulationEvaluator, "_kernel", lambda self: None)


def _random_problem(cat, seed, n_t=150, objectives="mass,energy"):
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng, int(rng.integers(2, 6)))
    q = rng.uniform(-2, 2, size=(n_t, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    qd[::4] = 0.0                                   # rest samples: loop 3's doubled rows
    qd[rng.integers(0, n_t, 7), 0] = 0.0            # and per joint a different number of them
    stack = compute_stack(chain, rho, q, qd, qdd, [0, 0, -9.81], t=np.linspace(0, 2, n_t))
    st = SelectionSettings(objectives=objectives, dtype="float32", chunk=128)
    return design_problem(stack, cat, PAYLOAD, st), rng


@pytest.mark.parametrize("seed", range(6))
def test_compiled_evaluation_equals_numpy_bit_for_bit(cat, seed, monkeypatch):
    pr, rng = _random_problem(cat, seed)
    assert pr.evaluate.stress and pr.evaluate.need_energy
    pops = [rng.integers(0, pr.space.upper, size=(p, pr.space.n_genes))
            for p in (100, 37, 16, 17, 2, 1, 300)]
    fast = [pr.evaluate(X) for X in pops]
    _numpy_only(monkeypatch)
    for X, a in zip(pops, fast):
        b = pr.evaluate(X)
        np.testing.assert_array_equal(a.G, b.G)
        np.testing.assert_array_equal(a.mass_kg, b.mass_kg)
        np.testing.assert_array_equal(a.energy_j, b.energy_j)


def _numpy_layout(rng, n, nc, counts):
    """Torque rows as evaluate.py lays them out: per joint k moving rows, r rest rows, their
    negated copies, zero padding; some columns zero for a whole joint."""
    rows = max(k + 2 * r for k, r in counts)
    m, qdd, w = np.zeros((n, rows, nc)), np.zeros((n, rows)), np.zeros((n, rows))
    for j, (k, r) in enumerate(counts):
        block = rng.standard_normal((k + r, nc))
        block[:, rng.random(nc) < 0.4] = 0.0
        m[j, :k + r], m[j, k + r:k + 2 * r] = block, -block[k:]
        q = rng.standard_normal(k + r)
        qdd[j, :k + r], qdd[j, k + r:k + 2 * r] = q, -q[k:]
        w[j, :k] = rng.uniform(0, 1, k)
    return (m.reshape(n * rows, nc).astype(np.float32), qdd.astype(np.float32),
            w.astype(np.float32), rows)


def test_torque_pass_against_plain_loops():
    rng = np.random.default_rng(7)
    n, nc, p, counts = 3, 9, 21, [(40, 13), (53, 0), (30, 23)]
    m, qdd, w, rows = _numpy_layout(rng, n, nc, counts)
    c = rng.uniform(0, 2, (nc, p)).astype(np.float32)
    jr = rng.uniform(0, 1, (n, p)).astype(np.float32)
    layout = TorqueRows(m, qdd, w, *zip(*counts))
    assert layout.n_col.sum() < n * nc            # zero columns left out
    got = torque_pass(kernel(), layout, c, jr)
    tau = (m.astype(float) @ c.astype(float)).reshape(n, rows, p)   # every row, plainly
    tot = tau + qdd[:, :, None] * jr[:, None, :].astype(float)
    pos = np.maximum(tot, 0)
    ref = np.stack([tau.max(1), tau.min(1), tot.max(1), tot.min(1), (pos**2).sum(1),
                    np.einsum("jtp,jt->jp", pos, w)])
    assert got.shape == (6, n, p)
    np.testing.assert_allclose(got, ref, rtol=2e-5, atol=2e-5 * np.abs(ref).max())
    no_w = torque_pass(kernel(), layout, c, jr, energy=False)
    np.testing.assert_array_equal(no_w[:5], got[:5])
    np.testing.assert_array_equal(no_w[5], 0)


def test_stress_pass_against_plain_loops():
    rng = np.random.default_rng(8)
    k, nc, p = 41, 7, 19
    comp = rng.standard_normal((4, k, nc)).astype(np.float32)
    comp[:, :, 2] = 0.0                                     # a column the kernel leaves out
    comp[0, :, 3] = comp[2, :, 4:] = comp[3, :, :2] = 0.0    # zero in some components only
    comp[1] = 0.0                                           # no torsion at all
    ca, ct, cb = (rng.uniform(0, 1, (nc, p)).astype(np.float32) for _ in range(3))
    layout = StressRows(comp)
    assert list(layout.cols) == [0, 1, 3, 4, 5, 6]
    got = stress_pass(kernel(), layout, ca, ct, cb)
    f = [x.astype(float) for x in (comp[0] @ ca, comp[1] @ ct, comp[2] @ cb, comp[3] @ cb)]
    ref = ((np.abs(f[0]) + np.hypot(f[2], f[3])) ** 2 + f[1] ** 2).max(axis=0)
    np.testing.assert_allclose(got, ref, rtol=2e-5)


@pytest.mark.parametrize("nc, p, m", [(14, 100, 4), (11, 128, 9), (16, 37, 12), (5, 64, 2)])
def test_quadratic_forms_equal_einsum_bit_for_bit(nc, p, m):
    rng = np.random.default_rng(nc * p)
    c = rng.uniform(0, 3, (nc, p))
    g = rng.standard_normal((m, nc, nc))
    g[:, rng.random(nc) < 0.3] = 0.0                # zero rows and columns are skipped
    g[:, :, rng.random(nc) < 0.3] = 0.0
    assert _quadratic_path(c.shape, g.shape) == ONE_CONTRACTION
    np.testing.assert_array_equal(quadratic_forms(kernel(), c, g),
                                  np.einsum("ip,jik,kp->jp", c, g, c, optimize=True))
    np.testing.assert_allclose(quadratic_forms(kernel(), c, g),
                               [[cc @ gj @ cc for cc in c.T] for gj in g], rtol=1e-12)


def test_ga_takes_the_same_path_with_and_without_the_kernel(cat, monkeypatch):
    chain = reference_chain("scara")
    t, q, qd, qdd = sine_trajectory(4, 200, [1.2, 1.5, 0.08, 2.0], offset=[0, 0, 0.1, 0])
    qd[:9] = 0.0
    stack = regressor_stack(chain, chain.rho_vector(), q, qd, qdd, [0, 0, -9.81], t,
                            cache=False)
    st = SelectionSettings(population=40, generations=30, stall_generations=10)

    def run():
        return select_drivetrain(stack, cat, PAYLOAD, np.random.default_rng(5), st)

    fast = run()
    _numpy_only(monkeypatch)
    slow = run()
    assert (fast.generations, fast.n_evaluations) == (slow.generations, slow.n_evaluations)
    assert fast.closest == slow.closest
    np.testing.assert_array_equal(fast.population, slow.population)


def test_describe_reports_the_evaluation_exactly(cat):
    pr, rng = _random_problem(cat, 11)
    X = rng.integers(0, pr.space.upper, size=(60, pr.space.n_genes))
    e = pr.evaluate(X)
    designs = pr.describe(X, e)
    for k, d in enumerate(designs):
        assert d.genome == tuple(int(v) for v in X[k]) and type(d.genome[0]) is int
        assert (d.mass_kg, d.energy_j, d.violation) == (float(e.mass_kg[k]),
                                                        float(e.energy_j[k]), float(e.cv[k]))
        assert d.feasible is bool(e.feasible[k])
        assert d.constraints == tuple(zip(e.names, (float(v) for v in e.G[k])))
