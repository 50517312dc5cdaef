"""Loop-3 benchmark: designs evaluated per second with the batched product, and a default GA run.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/loop3.py [--samples 1000] [--quick]
        [--compiled-only] [--accuracy-only]

Case: the 7-DoF reference robot (lwr), a smooth joint trajectory of N_T samples, gravity -z,
3 kg payload, the shipped catalogs (15 motors, 39 gears, 8 x 5 tube sizes; 20 genes). Reports
the best of several repeats (the machine is shared and noisy).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from dataclasses import replace

import numpy as np

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from synth_cli.catalog import load_catalogs  # noqa: E402
from synth_cli.regressors import regressor_stack  # noqa: E402
from synth_cli.robots import reference_chain  # noqa: E402
from synth_cli.selection import (Payload, SelectionSettings, design_problem,  # noqa: E402
                                 select_drivetrain)
from synth_cli.selection.settings import Accuracy  # noqa: E402


def trajectory(n, n_samples, period_s=2.0):
    t = np.linspace(0, period_s, n_samples)
    w = 2 * np.pi / period_s
    amp = np.linspace(1.0, 0.5, n)
    arg = w * t[:, None] + np.arange(n)
    return t, amp * np.sin(arg), amp * w * np.cos(arg), -amp * w * w * np.sin(arg)


def rate(problem, X, repeats, cpu=False):
    """Designs per second, best of `repeats`; cpu=True: (wall rate, rate from the thread's
    CPU time) - the CPU time leaves out the waits for the other jobs of a shared machine (it
    counts only with threads = 1)."""
    problem.evaluate(X[:50])
    best, best_cpu = np.inf, np.inf
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.thread_time()
        problem.evaluate(X)
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.thread_time() - c0)
    return (X.shape[0] / best, X.shape[0] / best_cpu) if cpu else X.shape[0] / best


def accuracy_rates(stack, cat, payload, base, X, repeats):
    """Designs per second with the accuracy constraints off and on, same run, same designs
    (interleaved repeats, best of each, so machine noise hits both alike)."""
    cases = [("off", base),
             ("deviation", replace(base, accuracy=Accuracy(max_deviation_m=1e-3))),
             ("deviation + payload deviation", replace(base, accuracy=Accuracy(
                 max_deviation_m=1e-3, max_payload_deviation_m=5e-4))),
             ("deviation + payload + natural frequency", replace(base, accuracy=Accuracy(
                 max_deviation_m=1e-3, max_payload_deviation_m=5e-4,
                 min_natural_frequency_hz=8.0)))]
    problems = []
    for label, st in cases:
        t0 = time.perf_counter()
        problems.append((label, design_problem(stack, cat, payload, st)))
        print(f"  setup {label}: {time.perf_counter() - t0:.2f} s")
    best = {label: 0.0 for label, _ in cases}
    best_cpu = dict(best)
    load0 = os.getloadavg()
    for _ in range(repeats):
        for label, pr in problems:
            wall, cpu = rate(pr, X, 1, cpu=True)
            best[label] = max(best[label], wall)
            best_cpu[label] = max(best_cpu[label], cpu)
    load1 = os.getloadavg()
    from synth_cli.stiffness.fused import kernel
    print("accuracy constraints (stress on, %s, %d thread(s), chunk %d; best of %d; load "
          "average %.1f before, %.1f after; gear pass: %s):" % (
              base.dtype, base.threads, base.chunk, repeats, load0[0], load1[0],
              "compiled kernel" if kernel() is not None else "numpy (no compiler)"))
    print("| accuracy | designs/s (wall) | on / off | designs/s (thread CPU time) | on / off |")
    print("|---|---|---|---|---|")
    for label, _ in cases:
        print(f"| {label} | {best[label]:,.0f} | {best[label] / best['off']:.2f} | "
              f"{best_cpu[label]:,.0f} | {best_cpu[label] / best_cpu['off']:.2f} |")


def compiled_rates(stack, cat, payload, base, X, repeats):
    """float32 designs/s with loop 3's compiled passes (selection/kernel.py) and with the
    numpy path, interleaved in one run (the evaluations are the same to the bit)."""
    from synth_cli.selection.evaluate import PopulationEvaluator
    from synth_cli.selection.kernel import kernel
    if kernel() is None:
        print("compiled passes: not available (no C compiler)")
        return
    pr = design_problem(stack, cat, payload, replace(base, dtype="float32"))
    numpy_only = PopulationEvaluator._kernel
    best = {"compiled": (0.0, 0.0), "numpy": (0.0, 0.0)}
    load0 = os.getloadavg()
    for _ in range(repeats):
        for label in best:
            if label == "numpy":
                PopulationEvaluator._kernel = lambda self: None
            try:
                wall, cpu = rate(pr, X, 1, cpu=True)
            finally:
                PopulationEvaluator._kernel = numpy_only
            best[label] = (max(best[label][0], wall), max(best[label][1], cpu))
    load1 = os.getloadavg()
    print(f"float32 evaluation, stress on, chunk {base.chunk}, 1 thread, best of {repeats} "
          f"(load average {load0[0]:.1f} before, {load1[0]:.1f} after):")
    print("| path | designs/s (wall) | designs/s (thread CPU time) |")
    print("|---|---|---|")
    for label, (wall, cpu) in best.items():
        print(f"| {label} | {wall:,.0f} | {cpu:,.0f} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--robot", default="lwr")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--accuracy-only", action="store_true",
                    help="only the accuracy on/off comparison")
    ap.add_argument("--compiled-only", action="store_true",
                    help="only the float32 compiled/numpy comparison")
    ap.add_argument("--dtype", default="float64", choices=("float64", "float32"),
                    help="evaluation dtype of the accuracy comparison (the GA runs float32)")
    args = ap.parse_args()
    chain = reference_chain(args.robot)
    t, q, qd, qdd = trajectory(chain.n, args.samples)
    g = [0, 0, -9.81]
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        stack = regressor_stack(chain, chain.rho_vector(), q, qd, qdd, g, t, cache=tmp)
        t1 = time.perf_counter()
        regressor_stack(chain, chain.rho_vector(), q, qd, qdd, g, t, cache=tmp)
        t2 = time.perf_counter()
    print(f"{args.robot}, N_T = {args.samples}: stacks computed and stored {t1 - t0:.3f} s "
          f"(warm compiler cache), read back {t2 - t1:.3f} s; dim beta {stack.base.n_beta}")
    cat = load_catalogs()
    payload = Payload(3.0)
    base = SelectionSettings()
    problem = design_problem(stack, cat, payload, base)
    rng = np.random.default_rng(0)
    X = rng.integers(0, problem.space.upper, size=(2000, problem.space.n_genes))
    repeats = 2 if args.quick else 5
    compiled_rates(stack, cat, payload, base, X, repeats)
    if args.compiled_only:
        return
    accuracy_rates(stack, cat, payload, replace(base, dtype=args.dtype), X, repeats)
    if args.accuracy_only:
        return
    print("designs per second (2000 random designs, best of %d):" % repeats)
    print("| stress | dtype | threads | chunk | designs/s |")
    print("|---|---|---|---|---|")
    combos = [(s, d, th, c) for s in (False, True) for d in ("float64", "float32")
              for th in (1, 2) for c in (64, 128, 256)]
    if args.quick:
        combos = [(s, d, th, 256) for s in (False, True) for d in ("float64", "float32")
                  for th in (1, 2)]
    for stress, dtype, threads, chunk in combos:
        st = replace(base, stress=stress, dtype=dtype, threads=threads, chunk=chunk)
        pr = design_problem(stack, cat, payload, st)
        print(f"| {stress} | {dtype} | {threads} | {chunk} | {rate(pr, X, repeats):,.0f} |")
    e = problem.evaluate(X)
    print(f"feasible among random designs: {e.feasible.mean():.2%}")
    print("default GA (population 100, <= 100 generations, stall 25), mass objective:")
    for label, st in (("float64, 1 thread", base),
                      ("float32, 2 threads", replace(base, dtype="float32", threads=2))):
        for seed in range(2 if args.quick else 3):
            t0 = time.perf_counter()
            res = select_drivetrain(stack, cat, payload, np.random.default_rng(seed), st)
            wall = time.perf_counter() - t0
            d = res.closest
            print(f"  {label}, seed {seed}: {wall:.2f} s, {res.n_evaluations} evaluations, "
                  f"{res.generations} generations, feasible {d.feasible}, mass {d.mass_kg:.3f} kg")
    t0 = time.perf_counter()
    res = select_drivetrain(stack, cat, payload, np.random.default_rng(0),
                            replace(base, objectives="mass,energy"))
    print(f"NSGA-II mass,energy: {time.perf_counter() - t0:.2f} s, {res.n_evaluations} "
          f"evaluations, {len(res.pareto)} Pareto designs")


if __name__ == "__main__":
    main()
