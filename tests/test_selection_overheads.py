"""Loop 3's cheaper bookkeeping (issue 15, branch small15) against the first-written code it
replaces, kept here as the reference: the same numbers bit for bit (the GA must take the same
path). The design space's gathers for all joints at once, the stress pass on the used rows
of c only, the evaluator's float64 precomputation shared between dtypes."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from chains import random_chain
from synth_cli.catalog import load_catalogs
from synth_cli.chain import JointType
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection import Payload, SelectionSettings, design_problem
from synth_cli.selection.evaluate import PopulationEvaluator
from synth_cli.selection.kernel import StressRows, kernel, stress_pass, stress_peaks
from synth_cli.selection.select import _retyped

PAYLOAD = Payload(2.0, com_m=(0.01, 0.0, 0.02))


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def _problem(cat, seed, n_t=120, dtype="float32", objectives="mass,energy"):
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng, int(rng.integers(2, 7)))
    q = rng.uniform(-2, 2, size=(n_t, chain.n))
    qd, qdd = rng.uniform(-1, 1, size=q.shape), rng.uniform(-3, 3, size=q.shape)
    qd[::5] = 0.0
    stack = compute_stack(chain, rho, q, qd, qdd, [0, 0, -9.81], t=np.linspace(0, 2, n_t))
    st = SelectionSettings(objectives=objectives, dtype=dtype, chunk=128)
    return design_problem(stack, cat, PAYLOAD, st), stack, rng


# -- the first-written per-joint loops (main 029cd38), the reference ----------------------
def _drive_properties_loop(space, X):
    mot = X[:, 0:2 * space.n:2].T
    tr = X[:, 1:2 * space.n:2].T
    m, g, lin = space._tables
    out = {k: np.empty(mot.shape) for k in
           ("ratio", "eta", "j_in", "mass", "t_peak", "t_rated", "w_max", "in_w_max",
            "out_peak", "out_rated", "out_v_max", "s_perp", "s_ax", "motor_mass",
            "transmission_mass")}
    for j in range(space.n):
        tab = g if space.types[j] is JointType.R else lin
        k, t = mot[j], tr[j]
        out["ratio"][j] = tab["ratio"][t]
        out["eta"][j] = tab["eta"][t]
        out["j_in"][j] = m["j"][k] + tab["j_in"][t]
        out["mass"][j] = m["mass"][k] + tab["mass"][t]
        out["motor_mass"][j], out["transmission_mass"][j] = m["mass"][k], tab["mass"][t]
        out["s_perp"][j] = m["s_perp"][k] + tab["s_perp"][t]
        out["s_ax"][j] = m["s_ax"][k] + tab["s_ax"][t]
        out["t_peak"][j], out["t_rated"][j], out["w_max"][j] = (m["t_peak"][k],
                                                                m["t_rated"][k], m["w"][k])
        out["in_w_max"][j] = tab["in_w"][t]
        out["out_peak"][j], out["out_rated"][j] = tab["peak"][t], tab["rated"][t]
    out["j_reflected"] = out["ratio"] ** 2 * out["j_in"]
    return out


def _housings_loop(space, X):
    mot, tr = X[:, 0:2 * space.n:2].T, X[:, 1:2 * space.n:2].T
    m, g, lin = space._tables
    radius, length = np.empty(mot.shape), np.empty(mot.shape)
    for j in range(space.n):
        tab = g if space.types[j] is JointType.R else lin
        radius[j] = np.maximum(m["diameter"][mot[j]], tab["diameter"][tr[j]]) / 2
        length[j] = np.maximum(m["length"][mot[j]], tab["length"][tr[j]])
    return radius, length


def _tube_properties_first(space, X):
    off = 2 * space.n
    ods = np.asarray(space.catalogs.tubes.outer_diameters_m)
    walls = np.asarray(space.catalogs.tubes.wall_thicknesses_m)
    big_r = ods[X[:, off::2].T] / 2 if space.tube_links else np.zeros((0, X.shape[0]))
    wall = walls[X[:, off + 1::2].T] if space.tube_links else np.zeros((0, X.shape[0]))
    small_r = big_r - wall
    area = np.pi * (big_r**2 - small_r**2)
    lengths = np.array([space.geometry.tube_length(i) for i in space.tube_links])
    mass = space.density_kg_m3 * area * lengths[:, None] if space.tube_links else area
    w_bend = np.pi * (big_r**4 - small_r**4) / (4 * np.where(big_r > 0, big_r, 1))
    return {"R": big_r, "r": small_r, "area": area, "mass": mass, "w_bend": w_bend,
            "w_torsion": 2 * w_bend}


def _stress_first(lib, rows, c, area, w_bend):
    """`_von_mises_peak`'s compiled route of 029cd38: every row of c scaled."""
    ca, cb = (c / area).astype(np.float32), (c / w_bend).astype(np.float32)
    ct = (c * (np.sqrt(3.0) / (2 * w_bend))).astype(np.float32)
    full = StressRows.__new__(StressRows)
    full.cols, full.n_samples, full.comp = rows.cols, rows.n_samples, rows.comp
    return np.sqrt(stress_pass(lib, full, ca, ct, cb).astype(np.float64))


@pytest.mark.parametrize("seed", range(8))
def test_design_space_gathers_equal_the_per_joint_loops(cat, seed):
    pr, _, rng = _problem(cat, seed)
    sp = pr.space
    for p in (1, 7, 100):
        X = rng.integers(0, sp.upper, size=(p, sp.n_genes))
        got, ref = sp.drive_properties(X), _drive_properties_loop(sp, X)
        assert list(got) == list(ref)
        for k in ref:
            if k != "out_v_max":                      # never filled (np.empty) in either
                np.testing.assert_array_equal(got[k], ref[k], err_msg=k)
                assert got[k].dtype == ref[k].dtype and got[k].shape == ref[k].shape
        for a, b in zip(sp.housings(X), _housings_loop(sp, X)):
            np.testing.assert_array_equal(a, b)
        got, ref = sp.tube_properties(X), _tube_properties_first(sp, X)
        assert list(got) == list(ref)
        for k in ref:
            np.testing.assert_array_equal(got[k], ref[k], err_msg=k)


def test_the_seeds_cover_both_joint_kinds(cat):
    kinds = set()
    for seed in range(8):
        kinds |= set(_problem(cat, seed, n_t=8)[0].space.types)
    assert kinds == {JointType.R, JointType.P}


@pytest.mark.skipif(kernel() is None, reason="no C compiler for the kernel")
@pytest.mark.parametrize("seed", range(5))
def test_stress_on_the_used_rows_equals_every_row_scaled(cat, seed):
    pr, _, rng = _problem(cat, seed + 20)
    ev, sp = pr.evaluate, pr.space
    if not ev.stress:
        pytest.skip("no tube")
    rows = ev._compiled_rows[1]
    for p in (1, 16, 37, 100):
        X = rng.integers(0, sp.upper, size=(p, sp.n_genes))
        tubes = sp.tube_properties(X)
        c = np.vstack([sp.quantities(X), np.ones((1, p))])
        for t, r in enumerate(rows):
            got = np.sqrt(stress_peaks(kernel(), r, c, tubes["area"][t],
                                       tubes["w_bend"][t]).astype(np.float64))
            np.testing.assert_array_equal(
                got, _stress_first(kernel(), r, c, tubes["area"][t], tubes["w_bend"][t]))


@pytest.mark.parametrize("seed", range(4))
def test_retyped_evaluator_equals_a_fresh_one(cat, seed):
    pr, stack, rng = _problem(cat, seed + 40)
    check = _retyped(pr, stack, "float64")
    fresh = PopulationEvaluator(stack, pr.space, replace(pr.settings, dtype="float64"),
                                pr.evaluate.radius_limits)
    assert check.evaluate._pre is pr.evaluate._pre          # shared, not derived again
    for name in ("m", "qdd_s", "w_s", "gram", "h", "q2", "gram_out", "qd_max"):
        a, b = getattr(check.evaluate, name), getattr(fresh, name)
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b, err_msg=name)
    assert check.evaluate.row_counts == fresh.row_counts
    for a, b in zip(check.evaluate.wrench, fresh.wrench, strict=True):
        np.testing.assert_array_equal(a, b)
    X = rng.integers(0, pr.space.upper, size=(50, pr.space.n_genes))
    a, b = check.evaluate(X), fresh(X)
    for k in ("G", "mass_kg", "energy_j"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
    # and the float32 one is the one a fresh build gives
    f32 = PopulationEvaluator(stack, pr.space, pr.settings, pr.evaluate.radius_limits)
    np.testing.assert_array_equal(pr.evaluate(X).G, f32(X).G)
