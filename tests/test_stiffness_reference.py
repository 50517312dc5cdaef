"""The accuracy model against the independent Pinocchio reference (virtual spring joints, static
equilibrium by iteration) on random chains, and batched evaluation against a per-design loop."""

from __future__ import annotations

import numpy as np
import pytest

from chains import random_chain
from stiffness_reference import reference_of
from synth_cli.catalog import load_catalogs
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection import Payload, SelectionSettings, design_problem
from synth_cli.selection.settings import Accuracy

pytest.importorskip("pinocchio")
GRAVITY = np.array([0.0, 0.0, -9.81])
# synth's model is linear (the load-dependent geometric stiffness is left out): against the
# reference's exact equilibrium it differs by about 0.1-0.2 % per mm of deviation on these
# chains (2.2 % at 12 mm), so the comparison keeps to designs that deviate at most 5 mm
LINEAR_RANGE_M = 5e-3


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def _problem(chain, rho, q, cat, payload, qd=None, qdd=None, accuracy=None):
    z = np.zeros_like(q)
    stack = compute_stack(chain, rho, q, z if qd is None else qd, z if qdd is None else qdd,
                          GRAVITY)
    settings = SelectionSettings(accuracy=accuracy or Accuracy())
    return design_problem(stack, cat, payload, settings)


def _stiff_designs(problem, rng, count):
    """Designs with gears from the stiffest quarter and tubes of 40-80 mm (deflections of a
    few mm at most, where the reference's geometric effects stay well below 2 %)."""
    sp = problem.space
    X = rng.integers(0, sp.upper, size=(count, sp.n_genes))
    for j in range(sp.n):
        X[:, 2 * j + 1] = rng.integers(3 * sp.upper[2 * j + 1] // 4, sp.upper[2 * j + 1], count)
    off = 2 * sp.n
    X[:, off::2] = rng.integers(4, 8, size=X[:, off::2].shape)
    X[:, off + 1::2] = rng.integers(2, 5, size=X[:, off + 1::2].shape)
    return X


# seed 1 (three designs, ~7 s) is the default suite's Pinocchio spring check; seed 0 (one
# larger chain, 30-45 s) and 2-4 are slow
@pytest.mark.parametrize("seed", [1] + [pytest.param(s, marks=pytest.mark.slow)
                                      for s in (0, 2, 3, 4)])
def test_tool_deviation_equals_pinocchio_springs(seed, cat):
    rng = np.random.default_rng(100 + seed)
    chain, rho = random_chain(rng, int(rng.integers(2, 6)))
    q = rng.uniform(-np.pi, np.pi, size=(2, chain.n)) * [
        1.0 if j.type.value == "R" else 0.3 / np.pi for j in chain.joints]
    payload = Payload(1.0, com_m=(0.02, 0.0, 0.03))
    problem = _problem(chain, rho, q, cat, payload)
    acc = problem.evaluate.accuracy
    checked = 0
    for x in _stiff_designs(problem, rng, 8):
        X = x[None]
        tubes = problem.space.tube_properties(X)
        c = np.vstack([problem.space.quantities(X), np.ones((1, 1))])
        d = acc.deflection(X, c, tubes, payload=False)
        if np.linalg.norm(d.total[..., 0], axis=1).max() > LINEAR_RANGE_M or checked >= 3:
            continue
        for t in range(q.shape[0]):
            ref = reference_of(problem, chain, rho, x, q[t], GRAVITY)
            ours = d.total[t, :, 0]
            err = np.linalg.norm(ours - ref) / np.linalg.norm(ref)
            print(f"seed {seed} sample {t}: |ref| {np.linalg.norm(ref) * 1e3:.3f} mm, "
                  f"error {err:.2%}")
            assert err <= 0.02, (ours, ref)
        checked += 1
    assert checked >= 1


def test_batched_evaluation_equals_a_per_design_loop(cat):
    rng = np.random.default_rng(7)
    chain, rho = random_chain(rng, 4)
    n_t = 30
    q = rng.uniform(-2, 2, size=(n_t, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    accuracy = Accuracy(max_deviation_m=1e-3, max_payload_deviation_m=5e-4,
                        min_natural_frequency_hz=8.0)
    problem = _problem(chain, rho, q, cat, Payload(3.0), qd, qdd, accuracy)
    X = rng.integers(0, problem.space.upper, size=(150, problem.space.n_genes))
    e = problem.evaluate(X)
    k = len(problem.evaluate.accuracy.names)
    for i in range(0, 150, 17):
        one = problem.evaluate(X[i:i + 1])
        np.testing.assert_allclose(one.G[0, -k:], e.G[i, -k:], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(one.deflection_m[0], e.deflection_m[i], rtol=1e-9)


def test_blocked_worst_equals_the_full_arrays(cat):
    """`ToolDeflection.worst` (the loop-3 path, sample blocks) equals the maxima of
    `evaluate`'s full arrays."""
    rng = np.random.default_rng(11)
    chain, rho = random_chain(rng, 5)
    q = rng.uniform(-2, 2, size=(300, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    problem = _problem(chain, rho, q, cat, Payload(3.0), qd, qdd)
    acc = problem.evaluate.accuracy
    X = rng.integers(0, problem.space.upper, size=(40, problem.space.n_genes))
    tubes = problem.space.tube_properties(X)
    c = np.vstack([problem.space.quantities(X), np.ones((1, 40))])
    d = acc.deflection(X, c, tubes, payload=True)
    inv_ea, inv_ei = acc.sections(tubes)
    for block, sub in ((37, 37), (37, 5), (300, 32)):     # sub-blocks of the gear curve too
        worst, worst_pl = acc.model.worst(c, acc.curves(X), inv_ea, inv_ei, True, block=block,
                                          sub=sub)
        np.testing.assert_allclose(worst, np.linalg.norm(d.total, axis=1).max(axis=0),
                                   rtol=1e-12)
        np.testing.assert_allclose(worst_pl, np.linalg.norm(d.payload, axis=1).max(axis=0),
                                   rtol=1e-12)
    # loop 3's path: the torques gathered from its signed rows (qd = 0 samples included)
    qd[::7] = 0.0
    problem = _problem(chain, rho, q, cat, Payload(3.0), qd, qdd,
                       Accuracy(max_deviation_m=1e-3, max_payload_deviation_m=5e-4))
    acc = problem.evaluate.accuracy
    e = problem.evaluate(X)
    d = acc.deflection(X, c, tubes, payload=True)
    np.testing.assert_allclose(e.deflection_m, np.linalg.norm(d.total, axis=1).max(axis=0),
                               rtol=1e-12)
    np.testing.assert_allclose(e.G[:, -1] + 1, np.linalg.norm(d.payload, axis=1).max(axis=0)
                               / 5e-4, rtol=1e-12)
