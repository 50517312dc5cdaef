"""Loop 2's early stop of duplicate starts (kinematics/dupstop.py), measured (not a test).

    SYNTH_CACHE_DIR=D OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/dupstop.py record \
        --task tasks/handling_3t3r.yaml --limit 40 --json /tmp/dup_record.json
    ... benchmarks/dupstop.py ab --task tasks/handling_3t3r.yaml --limit 40 --json /tmp/ab.json

`record`: every structure (benchmarks/loop2.py's selection; `--structure` picks some, with the
generators they have in the whole selection) through `synthesize` with the rule off and
every IPOPT iterate observed: per start and IPOPT step the known optima the step's NLP covers
(dupstop.covers) and per iteration the iterate's constraint violation and, per optimum, its
scaled design distance, its signature distance and its relative objective gap. Then the
rules of RULES (tolerances x consecutive iterations) are replayed on the record: a rule
firing on a start whose final optimum has the objective of the optimum it fired at (within
multistart.DISTINCT: a copy) is a hit (iterations saved: those after it, of that step and
the later ones), any other firing a false stop. `replay --json F` replays a record again.

`ab`: per structure three variants in turn (the order rotates), the same generator state,
NLPs built anew for each (untimed): "off" (no callback), "idle" (callback and the rule's
checks at every iteration, never firing: the overhead; its IPOPT runs must be those of
"off"), "on": candidates' objectives, statuses, IPOPT iterations, CPU of the starts
(`time.process_time`).
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from loop2 import structures_for  # noqa: E402

from synth_cli.kinematics import dupstop, multistart, problems, synthesize  # noqa: E402
from synth_cli.task import build_trajectory, load_task  # noqa: E402

# replayed rules: design, signature, objective, violation tolerances, consecutive iterations
RULES = [r for r in itertools.product((0, 1e-2, 3e-2, 1e-1), (0, 3e-2, 1e-1, 2e-1, 3e-1),
                                      (1e-4, 1e-3, 3e-3, 1e-2), (1e-4, 1e-2, 1e-1, 1.0),
                                      (1, 2))
         if r[0] or r[1]]


def _rng(task, structure, i, pipeline_seeds):
    if pipeline_seeds:
        from synth_cli.pipeline.job import structure_seed
        return np.random.default_rng(structure_seed(task.seed, structure.name).spawn(2)[0])
    return np.random.default_rng([task.seed, i])


def record(task_path: Path, limit: int | None, pipeline_seeds: bool, only=()) -> list[dict]:
    task = load_task(task_path)
    traj = build_trajectory(task)
    starts: list[dict] = []
    real = multistart.solve_start

    def observer(watch, x, f, g):
        steps = starts[-1]["steps"]
        if not steps or steps[-1]["watch"] is not watch:
            steps.append({"watch": watch, "targets": [t.start for t in watch.targets],
                          "its": []})
        best = [tuple(round(v, 8) for v in dist) for dist in watch.distances(x, f)]
        steps[-1]["its"].append((f, min(watch.violation(g), 1e300), best))

    def timed(*args, **kw):
        starts.append({"steps": []})
        t0 = time.process_time()
        out = real(*args, **kw)
        starts[-1].update(cpu_s=time.process_time() - t0, status=out.status,
                          iterations=out.iterations, objective=out.objective,
                          nsteps=out.steps)
        for s in starts[-1]["steps"]:
            s.pop("watch")
        return out

    dupstop.OBSERVER = observer
    problems.clear()
    multistart.solve_start = timed
    rows = []
    try:
        for i, structure in enumerate(structures_for(task.dof, limit)):
            if only and structure.name not in only:
                continue
            starts.clear()
            res = synthesize(structure, task, _rng(task, structure, i, pipeline_seeds),
                             trajectory=traj)
            rows.append({"structure": structure.name, "feasible": res.feasible,
                         "candidates": [c.objectives.total for c in res.candidates],
                         "starts": [dict(s) for s in starts]})
            print(f"  {structure.name:<14} feasible={res.feasible} "
                  f"{''.join('+' if s['status'] in multistart.CONVERGED else '-' for s in starts)}"
                  f" {sum(s['cpu_s'] for s in starts):6.2f} s", flush=True)
    finally:
        multistart.solve_start = real
        dupstop.OBSERVER = None
    return rows


def _final_match(row, j, i) -> bool:
    """Start j ended at start i's optimum."""
    a, b = row["starts"][j], row["starts"][i]
    if a["status"] not in multistart.CONVERGED or b["status"] not in multistart.CONVERGED:
        return False
    return abs(a["objective"] - b["objective"]) <= multistart.DISTINCT * (1 + abs(b["objective"]))


def replay(rows, tol_d, tol_s, tol_f, tol_v, consec):
    """-> hits, false stops (list), iterations saved, iterations of all starts, CPU saved
    (estimate: the start's CPU times the fraction of its iterations saved), CPU of all
    starts, and per hit that would have ended at a lower copy its relative difference."""
    hits, false, saved, total, cpu_saved, cpu_total = 0, [], 0, 0, 0.0, 0.0
    better = []  # hits that would have ended at a slightly lower copy: relative difference
    for row in rows:
        for j, s in enumerate(row["starts"]):
            total += s["iterations"]
            cpu_total += s["cpu_s"]
            done = 0
            for st in s["steps"]:
                run = 0
                for k, (f, viol, best) in enumerate(st["its"]):
                    fired = None
                    for t, (d, sd, gap) in zip(st["targets"], best):
                        if (d <= tol_d or sd <= tol_s) and gap <= tol_f and viol <= tol_v:
                            fired = t
                            break
                    run = run + 1 if fired is not None else 0
                    if run >= consec:
                        left = s["iterations"] - (done + k)
                        if _final_match(row, j, fired):
                            hits += 1
                            saved += left
                            lower = row["starts"][fired]["objective"] - s["objective"]
                            if lower > 1e-12 * (1 + abs(s["objective"])):  # a better copy
                                better.append(lower / abs(row["starts"][fired]["objective"]))
                            cpu_saved += s["cpu_s"] * left / max(s["iterations"], 1)
                        else:
                            false.append((row["structure"], j, fired, s["status"],
                                          s["objective"], row["starts"][fired]["objective"]))
                        break
                else:
                    done += max(len(st["its"]) - 1, 0)
                    continue
                break
    return hits, false, saved, total, cpu_saved, cpu_total, better


def duplicates(rows):
    """Converged starts that ended at an earlier start's optimum, and their iterations."""
    out = []
    for row in rows:
        for j, s in enumerate(row["starts"]):
            for i in range(j):
                if _final_match(row, j, i):
                    out.append((row["structure"], j, i, s["iterations"], s["cpu_s"],
                                any(i in st["targets"] for st in s["steps"])))
                    break
    return out


VARIANTS = ("off", "idle", "on")


def ab(task_path: Path, limit: int | None, pipeline_seeds: bool, only=()) -> list[dict]:
    """Per structure the variants in turn (rotated): "off" (DUP_STOP off: no callback), "idle"
    (the callback and the rule's checks at every iteration, tolerances that never fire: its
    overhead), "on". NLPs built anew for each (not timed); CPU of the IPOPT starts."""
    task = load_task(task_path)
    traj = build_trajectory(task)
    rows = []
    keep = dupstop.DUP_STOP, dupstop.TOL_DESIGN, dupstop.TOL_SIGNATURE
    real = multistart.solve_start
    cpu = [0.0]

    def timed(*args, **kw):
        t0 = time.process_time()
        try:
            return real(*args, **kw)
        finally:
            cpu[0] += time.process_time() - t0
    multistart.solve_start = timed
    try:
        for i, structure in enumerate(structures_for(task.dof, limit)):
            if only and structure.name not in only:
                continue
            out = {}
            k = len(rows) % 3
            for variant in VARIANTS[k:] + VARIANTS[:k]:
                dupstop.DUP_STOP = variant != "off"
                dupstop.TOL_DESIGN, dupstop.TOL_SIGNATURE = \
                    (-1.0, -1.0) if variant == "idle" else keep[1:]
                problems.clear()
                cpu[0] = 0.0
                res = synthesize(structure, task, _rng(task, structure, i, pipeline_seeds),
                                 trajectory=traj)
                out[variant] = {"cpu_s": cpu[0], "feasible": res.feasible,
                                "candidates": [c.objectives.total for c in res.candidates],
                                "iterations": sum(s.iterations for s in res.starts),
                                "starts": [(s.status.value, s.iterations) for s in res.starts]}
            rows.append({"structure": structure.name, **out})
            off, idle, on = (out[v] for v in VARIANTS)
            print(f"  {structure.name:<14} off {off['cpu_s']:6.2f} s {off['iterations']:5d} it"
                  f" | idle {idle['cpu_s']:6.2f} s"
                  f"{'' if idle['starts'] == off['starts'] else ' DIFFERENT'}"
                  f" | on {on['cpu_s']:6.2f} s {on['iterations']:5d} it, "
                  f"{sum(s[0] == 'Duplicate_Of_Earlier_Optimum' for s in on['starts'])} dup, "
                  f"{'same' if on['candidates'] == off['candidates'] else 'CHANGED'}",
                  flush=True)
    finally:
        multistart.solve_start = real
        dupstop.DUP_STOP, dupstop.TOL_DESIGN, dupstop.TOL_SIGNATURE = keep
        problems.clear()
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=["record", "ab", "replay"])
    parser.add_argument("--task", default="tasks/handling_3t3r.yaml")
    parser.add_argument("--limit", type=int, default=None)
    parser.add_argument("--pipeline-seeds", action="store_true")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--structure", action="append", default=[],
                        help="only these (their generators as in the whole sample)")
    args = parser.parse_args()
    if args.mode == "ab":
        rows = ab(Path(args.task), args.limit, args.pipeline_seeds, args.structure)
        total = {v: sum(r[v]["cpu_s"] for r in rows) for v in VARIANTS}
        its = {v: sum(r[v]["iterations"] for r in rows) for v in VARIANTS}
        print(f"IPOPT CPU off {total['off']:.1f} s, idle {total['idle']:.1f} s, on "
              f"{total['on']:.1f} s; iterations {its['off']} / {its['idle']} / {its['on']}; "
              f"candidates changed in "
              f"{sum(r['off']['candidates'] != r['on']['candidates'] for r in rows)}, statuses "
              f"in {sum(r['off']['feasible'] != r['on']['feasible'] for r in rows)}")
    else:
        rows = json.loads(args.json.read_text()) if args.mode == "replay" else \
            record(Path(args.task), args.limit, args.pipeline_seeds, args.structure)
        dups = duplicates(rows)
        print(f"{len(dups)} duplicate starts, {sum(d[3] for d in dups)} iterations, "
              f"{sum(d[4] for d in dups):.1f} s CPU; their optimum a target of the same NLP: "
              f"{sum(d[5] for d in dups)}")
        for tol_d, tol_s, tol_f, tol_v, consec in RULES:
            hits, false, saved, total, cs, ct, better = replay(rows, tol_d, tol_s, tol_f,
                                                               tol_v, consec)
            print(f"  d {tol_d:.0e} s {tol_s:.0e} f {tol_f:.0e} v {tol_v:.0e} x{consec}: "
                  f"hits {hits}, false {len(false)}, iterations saved {saved} of {total}, "
                  f"CPU ~{cs:.1f} of {ct:.1f} s, {len(better)} at a lower copy (max "
                  f"{max(better, default=0):.1e})" + (f"  FALSE {false[:3]}" if false else ""))
    if args.json and args.mode != "replay":
        args.json.write_text(json.dumps(rows))


if __name__ == "__main__":
    main()
