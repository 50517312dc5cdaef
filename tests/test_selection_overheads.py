"""Loop 3's cheaper bookkeeping (issue 15, branch small15) against the first-written code it
replaces, kept here as the reference: the same numbers bit for bit (the GA must take the same
path). The design space's gathers for all joints at once, the stress pass on the used rows
of c only, the evaluator's float64 precomputation shared between dtypes."""

from __future__ import annotations

from dataclasses import replace
from typing import Callable

import numpy as np
import pytest

from chains import random_chain
from synth_cli.catalog import load_catalogs
from synth_cli.chain import JointType
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection import Payload, SelectionSettings, design_problem
from synth_cli.selection.evaluate import PopulationEvaluator
from synth_cli.selection.ga import GAProgress, GAResult, _keys, _mutate, _rank, run_ga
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
            "out_peak", "out_rated", "s_perp", "s_ax", "motor_mass",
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


# run_ga of main 029cd38 (the duplicate check through a generator and np.fromiter)
def _run_ga_first(evaluate: Callable, upper, rng: np.random.Generator, *, population: int = 100,
           generations: int = 100, stall_generations: int = 25, crossover_rate: float = 0.9,
           mutation_rate: float | None = None, initial=None,
           callback: Callable[[GAProgress], None] | None = None) -> GAResult:
    """evaluate(X) -> (f (P,), cv (P,)), X integer (P, n_genes) with 0 <= X < upper."""
    upper = np.asarray(upper, dtype=np.int64)
    free = upper > 1
    n_genes = upper.size
    rate = mutation_rate if mutation_rate is not None else 1.0 / max(1, int(free.sum()))
    X = rng.integers(0, upper, size=(population, n_genes))
    if initial is not None:
        init = np.atleast_2d(np.asarray(initial, dtype=np.int64))[:population]
        X[:len(init)] = init
    f, cv = evaluate(X)
    n_eval = population
    order = _rank(f, cv)
    X, f, cv = X[order], f[order], cv[order]
    history, best, stall, gen = [], (cv[0], f[0]), 0, 0
    for gen in range(1, generations + 1):
        a, b = rng.integers(0, population, size=(2, population))
        parents = X[np.minimum(a, b)]                   # ranked population: lower index wins
        mates = parents[rng.permutation(population)]
        cross = (rng.random(population) < crossover_rate)[:, None] & \
            (rng.random(X.shape) < 0.5)
        kids = _mutate(np.where(cross, mates, parents), upper, rate, rng)
        seen = set(_keys(X))
        for _ in range(5):                              # re-mutate duplicates
            batch = set()
            # in the population or an earlier kid (a kid in the population need not join
            # the batch: its later copies are in the population too)
            dup = np.fromiter((k in seen or k in batch or batch.add(k) for k in _keys(kids)),
                              dtype=bool, count=population)
            if not dup.any():
                break
            kids[dup] = _mutate(kids[dup], upper, max(rate, 1.0 / n_genes), rng)
            forced = rng.integers(0, n_genes, size=int(dup.sum()))
            rows = np.flatnonzero(dup)
            kids[rows, forced] = rng.integers(0, upper[forced])
        fk, cvk = evaluate(kids)
        n_eval += population
        X = np.vstack([X, kids])
        f, cv = np.concatenate([f, fk]), np.concatenate([cv, cvk])
        order = _rank(f, cv)[:population]
        X, f, cv = X[order], f[order], cv[order]
        now = (cv[0], f[0])
        stall = 0 if now < best else stall + 1
        best = min(best, now)
        progress = GAProgress(gen, n_eval, float(f[0]) if cv[0] == 0 else float("inf"),
                              float(cv[0]))
        history.append(progress)
        if callback is not None:
            callback(progress)
        if stall >= stall_generations:
            break
    return GAResult(X, f, cv, gen, n_eval, tuple(history))


@pytest.mark.parametrize("seed", range(6))
def test_ga_takes_the_first_written_path(seed):
    upper = np.array([15, 39, 15, 39, 3, 8, 5, 8, 5, 1])
    w = np.random.default_rng(seed).uniform(0.5, 2, upper.size)

    def evaluate(X):                                  # duplicates are frequent: few optima
        f = np.round((X * w).sum(axis=1) / 4) + 0.1 * (X[:, 0] % 3)
        return f, np.maximum(0, 20 - (X[:, 1] + X[:, 3])) * 0.01

    runs = []
    for ga in (run_ga, _run_ga_first):
        rng = np.random.default_rng(seed + 100)
        runs.append((ga(evaluate, upper, rng, population=60, generations=80,
                        stall_generations=20), rng.bit_generator.state))
    (a, sa), (b, sb) = runs
    assert (a.generations, a.n_evaluations, a.history) == (b.generations, b.n_evaluations,
                                                           b.history)
    for k in ("X", "f", "cv"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
    assert sa == sb


@pytest.mark.parametrize("seed", range(4))
def test_quantities_with_the_row_of_ones_equal_stacking_them(cat, seed):
    pr, _, rng = _problem(cat, seed + 60, n_t=10)
    sp = pr.space
    for p in (1, 9, 100):
        X = rng.integers(0, sp.upper, size=(p, sp.n_genes))
        d, t = sp.drive_properties(X), sp.tube_properties(X)
        ref = np.vstack([sp.quantities(X, d, t), np.ones((1, p))])
        np.testing.assert_array_equal(sp.quantities_and_one(X, d, t), ref)
