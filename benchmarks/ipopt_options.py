"""Sweep of loop 2's IPOPT options: round 1 (and optionally rounds 2-3) of a fixed sample of
structures under several option sets, interleaved per structure (not a test).

    OPENBLAS_NUM_THREADS=1 SYNTH_CACHE_DIR=/tmp/x/cache .venv/bin/python \
        benchmarks/ipopt_options.py --json /tmp/x/sweep.jsonl \
        '{"name": "soc0", "cold": {"ipopt.max_soc": 0}}' \
        '{"name": "cmim0", "cold": {"ipopt.constr_mult_init_max": 0}}'
    .venv/bin/python benchmarks/ipopt_options.py --summary /tmp/x/sweep.jsonl

Each option set is a JSON object: "name", "cold" (entries added to `nlp.COLD_IPOPT`, the
options of a start's solves) and "warm" (added to every task DoF's `nlp.WARM_IPOPT`, the solves
of rounds 2-3 from earlier optima). The baseline (the options as they are, "base") runs first for every
structure and again after every second option set, so each structure sees base, A, B, base,
C, D, ... in one process within a minute or two (the machine drifts; compare IPOPT iterations
first, CPU second). The structure's problem is built once; before each run its solvers are
dropped, so they are built again with the options of the run (the keypoint functions and their
compiled code are kept). With `--rounds 3` and only "warm" option sets, round 1 runs once per
structure and every option set's rounds 2-3 start from its result. Seeds as `benchmarks/loop2.py`: the structure's index in
`enumerate_structures(dof)`.

`--summary` prints per option set the iterations and CPU against the mean of the baseline's
runs of the same structures, status changes, converged starts, and the relative differences of
the best round-1 objectives (median; those above 1e-6 by name).
"""

from __future__ import annotations

import argparse
import collections
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from synth_cli.kinematics import nlp, problems, synthesize
from synth_cli.structures import enumerate_structures
from synth_cli.task import build_trajectory, load_task

ROOT = Path(__file__).resolve().parent.parent
# 3T3R: ok in the 3T3R example (S6RRRRRR8, 6, 10 of its five best; four with 2-3 prismatic
# joints) and four that are infeasible after IPOPT (infeasible or iteration cap from 1-3 starts)
SAMPLE = ["S6RRRRRR8", "S6RRRRRR6", "S6RRRRRR10", "S6PPPRRR1", "S6PPRPRR1", "S6PRPRRR7",
          "S6RPRRPR11", "S6RRPRRR14", "S6RRRRPP3", "S6PRRPPR2",
          "S6RPPPRR1", "S6RPRRPR1", "S6RRPRPR1", "S6RPRRRR3"]
# the problem's cached solvers (nlp.py): built again with the options of a run
SOLVERS = ("nlp", "nlp_free", "_subsets", "_specs", "warm_solver", "warm_solver_free")
BASE = {"name": "base"}


def schedule(option_sets: list[dict]) -> list[dict]:
    """base, A, B, base, C, D, ..."""
    out = []
    for i, o in enumerate(option_sets):
        if i % 2 == 0:
            out.append(BASE)
        out.append(o)
    return out or [BASE]


def sweep(task_path: Path, names: list[str], option_sets: list[dict], rounds: int, sink):
    task = load_task(task_path)
    traj = build_trajectory(task)
    listed = list(enumerate_structures(task.dof))
    index = {s.name: i for i, s in enumerate(listed)}
    cold, warm = nlp.COLD_IPOPT, nlp.WARM_IPOPT
    try:
        for name in names:
            structure = listed[index[name]]
            problem, _, _ = problems.cached_problem(structure, task, traj)
            first = None  # round 1, when no option set changes its options
            for opts in schedule(option_sets):
                for attr in SOLVERS:
                    problem.__dict__.pop(attr, None)
                nlp.COLD_IPOPT = dict(cold, **opts.get("cold", {}))
                nlp.WARM_IPOPT = {dof: dict(o, **opts.get("warm", {})) for dof, o in warm.items()}
                row, result = _run(structure, task, traj, index[name], opts["name"], rounds,
                                   first)
                if rounds > 1 and not any("cold" in o for o in option_sets):
                    first = (row, result)
                sink(row)
    finally:
        nlp.COLD_IPOPT, nlp.WARM_IPOPT = cold, warm


def _run(structure, task, traj, i, label, rounds, first=None) -> tuple[dict, object]:
    """One run's row and round-1 result; `first`: (row, result) of round 1 to reuse."""
    if first is None:
        c0 = time.process_time()
        r = synthesize(structure, task, np.random.default_rng([task.seed, i]), trajectory=traj)
        row = {"structure": structure.name, "cpu_s": time.process_time() - c0,
               "status": r.status.value, "iterations": sum(s.iterations for s in r.starts),
               "starts": len(r.starts), "converged": sum(s.status.converged for s in r.starts),
               "best": r.candidates[0].objectives.total if r.candidates else None}
    else:
        row, r = first
    row = dict(row, options=label)
    if rounds > 1 and r.feasible:
        from loop2 import later_rounds  # benchmarks/loop2.py

        c0 = time.process_time()
        w = later_rounds(structure, task, traj, r, rounds)
        row.update(warm_cpu_s=time.process_time() - c0, warm_iterations=w["warm_iterations"],
                   warm_best=w["warm_best"][-1] if w["warm_best"] else None)
    return row, r


def summary(rows: list[dict], prefix: str = "") -> None:
    def mean(s, k):
        return statistics.mean(x[k] for x in base[s])

    by = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in rows:
        by[r["options"]][r["structure"]].append(r)
    base = by["base"]
    print(f"{'options':<18}{'n':>3}{'iters':>7}{'iters %':>9}{'cpu s':>7}{'cpu %':>7}"
          f"{'status':>7}{'conv':>5}{'rel med':>9}{'worse':>6}{'better':>7}  objective diffs")
    for label, runs in by.items():
        key_it, key_cpu, key_best = (f"{prefix}iterations", f"{prefix}cpu_s", f"{prefix}best")
        common = [s for s in runs if s in base and key_it in base[s][0] and key_it in runs[s][-1]]
        if not common:
            continue
        its = sum(runs[s][-1][key_it] for s in common)
        b_its = sum(mean(s, key_it) for s in common)
        cpu = sum(runs[s][-1][key_cpu] for s in common)
        b_cpu = sum(mean(s, key_cpu) for s in common)
        status = sum(runs[s][-1]["status"] != base[s][0]["status"] for s in common)
        conv = sum(runs[s][-1]["converged"] - base[s][0]["converged"] for s in common)
        rel = {}
        for s in common:
            a, b = base[s][0].get(key_best), runs[s][-1].get(key_best)
            if a is not None and b is not None:
                rel[s] = (b - a) / abs(a)
        med = statistics.median(abs(v) for v in rel.values()) if rel else 0.0
        diffs = " ".join(f"{s}:{v:+.1e}" for s, v in rel.items() if abs(v) > 1e-6)
        print(f"{label:<18}{len(common):>3}{its:>7}{100 * (its / b_its - 1):>+8.1f}%"
              f"{cpu:>7.1f}{100 * (cpu / b_cpu - 1):>+6.1f}%{status:>7}{conv:>+5}{med:>9.1e}"
              f"{sum(v > 1e-6 for v in rel.values()):>6}{sum(v < -1e-6 for v in rel.values()):>7}"
              f"  {diffs}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("options", nargs="*", help="option sets (JSON), see the docstring")
    parser.add_argument("--task", type=Path, default=ROOT / "tasks/handling_3t3r.yaml")
    parser.add_argument("--structure", action="append",
                        help="structure names (default: the 3T3R sample SAMPLE)")
    parser.add_argument("--rounds", type=int, default=1,
                        help="also run rounds 2..ROUNDS warm (benchmarks/loop2.py)")
    parser.add_argument("--json", type=Path, help="append one JSON row per run here")
    parser.add_argument("--summary", type=Path, nargs="+", help="summarize these JSON rows")
    args = parser.parse_args()
    if args.summary:
        rows = [json.loads(line) for p in args.summary for line in p.read_text().splitlines()]
        summary(rows)
        if any("warm_iterations" in r for r in rows):
            print("rounds 2-3:")
            summary(rows, "warm_")
        return
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    out = args.json.open("a") if args.json else None

    def sink(row):
        print(json.dumps(row), flush=True)
        if out:
            out.write(json.dumps(row) + "\n")
            out.flush()

    sweep(args.task, args.structure or SAMPLE, [json.loads(o) for o in args.options],
          args.rounds, sink)


if __name__ == "__main__":
    main()
