"""Benchmark of loop 2: wall time per structure for the example tasks (not a test).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/loop2.py                 # all three tasks
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/loop2.py --task tasks/handling_3t3r.yaml \
        --limit 12 --json /tmp/loop2.json

Structures come from `enumerate_structures(dof)` (every 2T1R and 3T1R structure; for 3T3R an
evenly spaced subset of `--limit`), plus the hand-made reference structures of
`synth_cli.kinematics.examples`. One process, one structure after the other.

With `--rounds 3` each structure also runs the pipeline's rounds 2 and 3: loop 2 again with
per-joint nominal links (round 2: drives ROUND2_DRIVE_KG, tubes ROUND2_TUBE_KG_M, like a
catalog selection; round 3: the same +-5 %), warm-started from the previous round's
candidates, on the cached NLP; printed as "warm" (both rounds together) with their IPOPT
iterations, beside round 1's.

Measured 2026-12-12, second session (2-core shared machine, load ~1, exact Hessian, S = 8,
M = 20, N_T = 1000; `--limit 40` for 2T1R/3T1R, `--limit 33` for 3T3R): planar_pick_place
11/11 feasible, median 0.62 s (max 1.19); scara_pick_place 36/36 feasible, median 0.96 s (max
1.76); handling_3t3r (33 evenly spaced + the industrial 6R) 13/34 feasible, median 4.58 s (max
9.3); after the faster start generation (274d6b2) 3T1R 0.87-1.03 s in three runs, 3T3R 4.26
s, 2T1R 0.52 s. First session, before the per-keypoint derivatives and mu_init 1e-3: 0.86 /
1.11 / 6.4 s.
With `hessian: limited-memory` the industrial 6R took 2.4 s, but most enumerated 3T3R
structures stalled at the iteration cap.

Measured (first session) with `--limit 6 --rounds 3` (planar, scara) and `--limit 4 --rounds 3` (3T3R), same
machine: round 1 median 1.08 / 1.00 / 6.5 s per structure (planar / scara / 3T3R), rounds 2
and 3 together median 0.16 / 0.10 / 2.4 s (max 0.34 / 0.21 / 3.3 s), IPOPT iterations of
rounds 2-3 about 5-20 % of round 1's (e.g. X6RRRRRR 61 vs 242, S3PRP2 10 vs 601).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time
from pathlib import Path

import numpy as np

from synth_cli.bodies import Environment
from synth_cli.dof import TaskDoF
from synth_cli.kinematics import NominalLinks, examples, problems, synthesize
from synth_cli.task import build_trajectory, load_task

ROOT = Path(__file__).resolve().parent.parent
TASKS = ["tasks/planar_pick_place.yaml", "tasks/scara_pick_place.yaml",
         "tasks/handling_3t3r.yaml"]
HAND_MADE = {TaskDoF.PLANAR: examples.planar_rrr, TaskDoF.SCHOENFLIES: examples.scara_rrpr,
             TaskDoF.GENERAL: examples.industrial_6r}


def structures_for(dof: TaskDoF, limit: int | None):
    found = [HAND_MADE[dof]()]
    try:
        from synth_cli.structures import enumerate_structures
    except ImportError:
        try:
            from synth_cli.structures.enumerate import enumerate_structures
        except ImportError:
            return found
    listed = list(enumerate_structures(dof))
    if limit is not None and limit < len(listed):
        listed = [listed[int(i)] for i in np.linspace(0, len(listed) - 1, limit)]
    return found + listed


ROUND2_DRIVE_KG = (2.0, 0.5)  # drive masses from joint 1 to joint n (linear in between)
ROUND2_TUBE_KG_M = (1.6, 0.6)


def round_links(n: int, k: int) -> NominalLinks:
    """Links of round k >= 2 (see the module docstring)."""
    f = 1.0 if k == 2 else 1.0 + 0.05 * np.cos(np.arange(n))
    return NominalLinks(tuple(np.linspace(*ROUND2_TUBE_KG_M, n) * f),
                        tuple(np.linspace(*ROUND2_DRIVE_KG, n) / f))


def later_rounds(structure, task, traj, result, rounds: int) -> dict:
    """Rounds 2..rounds, warm-started; time, iterations, best objectives, fallbacks."""
    t0, its, best, fallbacks = time.perf_counter(), 0, [], 0
    for k in range(2, rounds + 1):
        if not result.feasible:
            break
        n = len(structure.joints)
        previous = result.candidates
        result = synthesize(structure, task, np.random.default_rng(k), trajectory=traj,
                            links=round_links(n, k), warm_start=previous)
        its += sum(s.iterations for s in result.starts)
        fallbacks += len(result.starts) > len(previous)
        best.append(result.candidates[0].objectives.total if result.feasible else None)
    return {"warm_s": time.perf_counter() - t0, "warm_iterations": its, "warm_best": best,
            "warm_fallbacks": fallbacks}


def without_bodies(task):
    """The task with self-collision off and no environment (loop 2 as before bodies)."""
    return dataclasses.replace(task, environment=Environment(),
                               bodies=dataclasses.replace(task.bodies, self_collision=False))


def run_task(path: Path, limit: int | None, names: list[str] | None, rounds: int = 1,
             bodies: str = "on", fresh: bool = False):
    task = load_task(path)
    if bodies == "both":
        on, off = run_both(task, limit, names, fresh)
        return {"on": on[0], "off": off[0]}, {"on": on[1], "off": off[1]}
    if bodies == "off":
        task = without_bodies(task)
    return run_one(task, limit, names, rounds)


def run_both(task, limit, names, fresh: bool = False):
    """Every structure with the task's bodies and environment and without them, interleaved
    (on, off, on, off, ...) in one process, so both see the same machine; prints the
    ratio of the medians. The "off" run of a structure takes over what the "on" run built
    that does not depend on the bodies (`Loop2Problem.adopt`: the keypoint functions, their
    compiled code, the batched kinematics), as the pipeline's rounds 2 and 3 do; `fresh`:
    the in-process problem cache is cleared before every run, so each builds what it needs
    (as a structure's first round does; the compiled-code cache on disk stays)."""
    runs = {"on": [], "off": []}
    free = without_bodies(task)
    traj = build_trajectory(task)
    for i, structure in enumerate(structures_for(task.dof, limit)):
        if names and structure.name not in names:
            continue
        for label, t in (("on", task), ("off", free)):
            if fresh:
                problems.clear()
            print(f" [{label}]", end="")
            runs[label].append(_one(structure, t, traj, i, 1))
    out = {}
    for label, rows in runs.items():
        out[label] = (_summary(task if label == "on" else free, rows, 1), rows)
    s_on, s_off = out["on"][0], out["off"][0]
    print(f"{task.name}: on/off median time {s_on['median_s'] / s_off['median_s']:.2f}, "
          f"median CPU {s_on['cpu_median_s'] / s_off['cpu_median_s']:.2f}, total CPU "
          f"{s_on['cpu_total_s'] / s_off['cpu_total_s']:.2f}; feasible {s_on['feasible']} "
          f"on, {s_off['feasible']} off", flush=True)
    return out["on"], out["off"]


def run_one(task, limit: int | None, names: list[str] | None, rounds: int = 1):
    traj = build_trajectory(task)
    rows = []
    for i, structure in enumerate(structures_for(task.dof, limit)):
        if names and structure.name not in names:
            continue
        rows.append(_one(structure, task, traj, i, rounds))
    return _summary(task, rows, rounds), rows


def _one(structure, task, traj, i, rounds):
    """Loop 2 of one structure (and its warm rounds); prints and returns its row."""
    t0, c0 = time.perf_counter(), time.process_time()
    result = synthesize(structure, task, np.random.default_rng([task.seed, i]),
                        trajectory=traj)
    elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    warm = later_rounds(structure, task, traj, result, rounds) if rounds > 1 else {}
    best = result.candidates[0].objectives if result.candidates else None
    row = {"structure": structure.name, "time_s": elapsed, "cpu_s": cpu,
           "build_s": result.build_time_s, "status": result.status.value,
           "converged": sum(s.status.converged for s in result.starts),
           "starts": len(result.starts), "candidates": len(result.candidates),
           "best_total": best.total if best else None,
           "best_effort_n2m2": best.effort_n2m2 if best else None,
           "best_size_m": best.size_m if best else None,
           "iterations": sum(s.iterations for s in result.starts),
           "reason": result.reason, **warm}
    r = row
    later = (f" | warm {r['warm_s']:5.2f} s, {r['warm_iterations']} it vs "
             f"{r['iterations']}" + (f", {r['warm_fallbacks']} fallbacks"
                                     if r["warm_fallbacks"] else "")
             if warm and result.feasible else "")
    print(f"  {r['structure']:<14} {r['time_s']:6.2f} s, cpu {r['cpu_s']:6.2f} s "
          f"(build {r['build_s']:4.2f})"
          f"  {r['status']:<10} {r['converged']}/{r['starts']} converged, "
          f"{r['candidates']} candidates"
          + (f", best {r['best_total']:.4f}" if best else f": {r['reason']}") + later,
          flush=True)
    return row


def _summary(task, rows, rounds):
    times = [r["time_s"] for r in rows]
    cpus = [r["cpu_s"] for r in rows]
    summary = {"task": task.name, "dof": task.dof.value, "structures": len(rows),
               "feasible": sum(r["status"] == "feasible" for r in rows),
               "median_s": statistics.median(times), "max_s": max(times),
               "total_s": sum(times), "cpu_median_s": statistics.median(cpus),
               "cpu_total_s": sum(cpus)}
    warm_times = [r["warm_s"] for r in rows if r.get("warm_best")]
    if warm_times:
        summary.update(warm_median_s=statistics.median(warm_times), warm_max_s=max(warm_times),
                       warm_total_s=sum(warm_times))
    print(f"{task.name}: {summary['feasible']}/{summary['structures']} feasible, median "
          f"{summary['median_s']:.2f} s, max {summary['max_s']:.2f} s, total "
          f"{summary['total_s']:.1f} s; cpu median {summary['cpu_median_s']:.2f} s, total "
          f"{summary['cpu_total_s']:.1f} s" + (
              f"; rounds 2-{rounds} (feasible ones) median {summary['warm_median_s']:.2f} s, "
              f"max {summary['warm_max_s']:.2f} s, total {summary['warm_total_s']:.1f} s"
              if warm_times else ""), flush=True)
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", action="append", help="task file (repeatable)")
    parser.add_argument("--limit", type=int, default=12,
                        help="structures per task at most, evenly spaced (default 12)")
    parser.add_argument("--structure", action="append", help="only these structure names")
    parser.add_argument("--rounds", type=int, default=1,
                        help="also run the pipeline's warm rounds 2..ROUNDS (default 1: none)")
    parser.add_argument("--bodies", choices=("on", "off", "both"), default="on",
                        help="on: the task as it is; off: self-collision off and no "
                        "environment; both: each structure on and off, interleaved, and the "
                        "on/off ratio of the median times")
    parser.add_argument("--fresh-problems", action="store_true",
                        help="with --bodies both: clear the in-process problem cache before "
                        "every run (the off run does not take over the on run's build)")
    parser.add_argument("--json", type=Path, help="write the timings here")
    args = parser.parse_args()
    out = []
    for task in args.task or [str(ROOT / t) for t in TASKS]:
        print(f"== {task}", flush=True)
        summary, rows = run_task(Path(task), args.limit, args.structure, args.rounds,
                                 args.bodies, args.fresh_problems)
        out.append({"summary": summary, "rows": rows})
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
