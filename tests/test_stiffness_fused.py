"""The compiled gear pass of `ToolDeflection.worst` (stiffness/fused.py) against the numpy path
it replaces: the worst deviations, loop 3's constraint rows and the GA's picks."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from chains import random_chain
from loop3_cases import sine_trajectory
from synth_cli.catalog import load_catalogs
from synth_cli.chain import Chain, Joint, JointType, Placement
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection import Payload, SelectionSettings, design_problem, select_drivetrain
from synth_cli.selection.settings import Accuracy
from synth_cli.stiffness import model
from synth_cli.stiffness.fused import kernel

pytestmark = pytest.mark.skipif(kernel() is None, reason="no C compiler for the kernel")
ACC = Accuracy(max_deviation_m=1e-3, max_payload_deviation_m=5e-4)


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def _problem(cat, seed, n_t, dtype="float64", accuracy=ACC, rest_every=5):
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng, 5)
    q = rng.uniform(-2, 2, size=(n_t, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    qd[::rest_every] = 0.0                       # rest samples: loop 3's doubled rows
    stack = compute_stack(chain, rho, q, qd, qdd, [0, 0, -9.81])
    st = SelectionSettings(accuracy=accuracy, dtype=dtype, chunk=48)
    return design_problem(stack, cat, Payload(3.0, com_m=(0.01, 0.0, 0.02)), st), rng


def _with(fused):
    orig = model.ToolDeflection.worst

    def worst(self, *a, **k):
        return orig(self, *a, **{**k, "fused": fused})
    return orig, worst


@pytest.mark.parametrize("dtype, rtol", [("float64", 1e-12), ("float32", 1e-5)])
def test_fused_worst_equals_the_numpy_path(cat, dtype, rtol):
    problem, rng = _problem(cat, 3, 301, dtype)
    acc = problem.evaluate.accuracy
    X = rng.integers(0, problem.space.upper, size=(70, problem.space.n_genes))
    tubes = problem.space.tube_properties(X)
    c = np.vstack([problem.space.quantities(X), np.ones((1, 70))])
    inv_ea, inv_ei = acc.sections(tubes)
    d = acc.deflection(X, c, tubes, payload=True)
    full = np.linalg.norm(d.total, axis=1).max(axis=0)
    full_pl = np.linalg.norm(d.payload, axis=1).max(axis=0)
    for payload in (False, True):
        for block in (37, 128, 301):
            args = (c, acc.curves(X), inv_ea, inv_ei, payload)
            a = acc.model.worst(*args, block=block, fused=False)
            b = acc.model.worst(*args, block=block, fused=True)
            np.testing.assert_allclose(b[0], a[0], rtol=rtol)
            np.testing.assert_allclose(b[0], full, rtol=10 * rtol)
            if payload:
                np.testing.assert_allclose(b[1], a[1], rtol=rtol)
                np.testing.assert_allclose(b[1], full_pl, rtol=10 * rtol)
            else:
                assert b[1] is None
    # loop 3's path: the torques gathered from its signed rows
    orig, fused = _with(True)
    _, plain = _with(False)
    try:
        model.ToolDeflection.worst = plain
        e0 = problem.evaluate(X)
        model.ToolDeflection.worst = fused
        e1 = problem.evaluate(X)
    finally:
        model.ToolDeflection.worst = orig
    np.testing.assert_allclose(e1.G, e0.G, rtol=rtol, atol=rtol)
    np.testing.assert_allclose(e1.deflection_m, e0.deflection_m, rtol=rtol)
    if dtype == "float64":
        np.testing.assert_allclose(e1.deflection_m, full, rtol=1e-12)


def test_without_payload_share_or_tubes(cat):
    """No payload (no payload part) and a chain whose links carry no tube."""
    problem, rng = _problem(cat, 5, 50, accuracy=Accuracy(max_deviation_m=1e-3))
    X = rng.integers(0, problem.space.upper, size=(9, problem.space.n_genes))
    orig, fused = _with(True)
    try:
        e1 = problem.evaluate(X)
        model.ToolDeflection.worst = _with(False)[1]
        e0 = problem.evaluate(X)
    finally:
        model.ToolDeflection.worst = orig
    np.testing.assert_allclose(e1.G, e0.G, rtol=1e-12, atol=1e-12)
    chain = Chain("r", (Joint(JointType.R, theta="q"),), ee=Placement())
    t, q, qd, qdd = sine_trajectory(1, 20, [0.8])
    stack = compute_stack(chain, chain.rho_vector(), q, qd, qdd, [0, -9.81, 0], t)
    pr = design_problem(stack, cat, Payload(1.0), SelectionSettings(accuracy=ACC))
    assert not pr.space.tube_links
    X = np.array([[0, g] for g in range(pr.space.upper[1])])
    acc = pr.evaluate.accuracy
    c = np.vstack([pr.space.quantities(X), np.ones((1, X.shape[0]))])
    tubes = pr.space.tube_properties(X)
    inv_ea, inv_ei = acc.sections(tubes)
    a = acc.model.worst(c, acc.curves(X), inv_ea, inv_ei, True, fused=False)
    b = acc.model.worst(c, acc.curves(X), inv_ea, inv_ei, True, fused=True)
    np.testing.assert_allclose(b, a, rtol=1e-12)


def test_ga_picks_the_same_designs(cat):
    chain = Chain("rrr", (Joint(JointType.R, theta="q", d=0.3),
                          Joint(JointType.R, alpha=math.pi / 2, theta="q"),
                          Joint(JointType.R, a=0.45, theta="q")), ee=Placement(x=0.4))
    t, q, qd, qdd = sine_trajectory(3, 60, [0.8, 0.5, 0.6], offset=[0, 0.3, -0.4])
    stack = compute_stack(chain, chain.rho_vector(), q, qd, qdd, [0, 0, -9.81], t)
    st = SelectionSettings(population=30, generations=25, stall_generations=10,
                           accuracy=Accuracy(max_deviation_m=2e-3, max_payload_deviation_m=1e-3))
    orig = model.ToolDeflection.worst
    picks = {}
    try:
        for fused in (False, True):
            model.ToolDeflection.worst = _with(fused)[1]
            for objectives in ("mass", "mass,deflection"):
                res = select_drivetrain(stack, cat, Payload(2.0), np.random.default_rng(4),
                                        replace(st, objectives=objectives))
                picks[fused, objectives] = (res.closest.genome, res.n_evaluations,
                                            [d.genome for d in res.pareto])
    finally:
        model.ToolDeflection.worst = orig
    for objectives in ("mass", "mass,deflection"):
        assert picks[True, objectives] == picks[False, objectives]
