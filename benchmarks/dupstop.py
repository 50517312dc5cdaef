"""Loop 2's early stop of duplicate starts (kinematics/dupstop.py), measured (not a test).

    SYNTH_CACHE_DIR=D OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/dupstop.py record \
        --task tasks/handling_3t3r.yaml --limit 40 --json /tmp/dup_record.json
    ... benchmarks/dupstop.py ab --task tasks/handling_3t3r.yaml --limit 40 --json /tmp/ab.json

`record`: every structure (benchmarks/loop2.py's selection) through `synthesize` with the rule
off and every IPOPT iterate observed: per start and IPOPT step the NLP's known optima (earlier
starts' optima of the same row set) and per iteration the iterate's scaled design distance to
each, its relative objective gap and its constraint violation. Then rules (tolerances x
consecutive iterations) are replayed on the record: a rule firing on a start whose final
optimum is the optimum it fired at (objective within multistart.DISTINCT, design within
1e-3) is a hit (iterations saved: those after it, of that step and the later ones), any other
firing is a false stop.

`ab`: each structure solved with the rule off and on, interleaved (the order alternates), the
same generator state: candidates' objectives, statuses, IPOPT iterations, CPU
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
RULES = [r for r in itertools.product((0, 1e-3, 1e-2, 3e-2, 1e-1), (0, 1e-3, 1e-2, 3e-2, 1e-1),
                                      (1e-5, 1e-4, 1e-3), (1e-6, 1e-4, 1e-2), (1, 2, 3))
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
    (estimate: the start's CPU times the fraction of its iterations saved)."""
    hits, false, saved, total, cpu_saved, cpu_total = 0, [], 0, 0, 0.0, 0.0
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
                            cpu_saved += s["cpu_s"] * left / max(s["iterations"], 1)
                        else:
                            false.append((row["structure"], j, fired, s["status"],
                                          s["objective"], row["starts"][fired]["objective"]))
                        break
                else:
                    done += max(len(st["its"]) - 1, 0)
                    continue
                break
    return hits, false, saved, total, cpu_saved, cpu_total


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


def ab(task_path: Path, limit: int | None, pipeline_seeds: bool, only=()) -> list[dict]:
    task = load_task(task_path)
    traj = build_trajectory(task)
    rows = []
    before = dupstop.DUP_STOP
    try:
        for i, structure in enumerate(structures_for(task.dof, limit)):
            if only and structure.name not in only:
                continue
            out = {}
            for on in ((False, True) if i % 2 else (True, False)):
                dupstop.DUP_STOP = True  # the callbacks are attached when the NLP is built
                problems.clear()
                dupstop.DUP_STOP = on
                t0 = time.process_time()
                res = synthesize(structure, task, _rng(task, structure, i, pipeline_seeds),
                                 trajectory=traj)
                out[on] = {"cpu_s": time.process_time() - t0, "feasible": res.feasible,
                           "candidates": [c.objectives.total for c in res.candidates],
                           "iterations": sum(s.iterations for s in res.starts),
                           "statuses": [s.status.value for s in res.starts]}
            same = out[True]["candidates"] == out[False]["candidates"]
            rows.append({"structure": structure.name, "off": out[False], "on": out[True]})
            print(f"  {structure.name:<14} off {out[False]['cpu_s']:6.2f} s "
                  f"{out[False]['iterations']:5d} it | on {out[True]['cpu_s']:6.2f} s "
                  f"{out[True]['iterations']:5d} it, dup "
                  f"{out[True]['statuses'].count('Duplicate_Of_Earlier_Optimum')} "
                  f"{'same' if same else 'CHANGED'}", flush=True)
    finally:
        dupstop.DUP_STOP = before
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
        off = sum(r["off"]["cpu_s"] for r in rows)
        on = sum(r["on"]["cpu_s"] for r in rows)
        print(f"CPU off {off:.1f} s, on {on:.1f} s; iterations "
              f"{sum(r['off']['iterations'] for r in rows)} -> "
              f"{sum(r['on']['iterations'] for r in rows)}; candidates changed in "
              f"{sum(r['off']['candidates'] != r['on']['candidates'] for r in rows)}")
    else:
        rows = json.loads(args.json.read_text()) if args.mode == "replay" else \
            record(Path(args.task), args.limit, args.pipeline_seeds, args.structure)
        dups = duplicates(rows)
        print(f"{len(dups)} duplicate starts, {sum(d[3] for d in dups)} iterations, "
              f"{sum(d[4] for d in dups):.1f} s CPU; their optimum a target of the same NLP: "
              f"{sum(d[5] for d in dups)}")
        for tol_d, tol_s, tol_f, tol_v, consec in RULES:
            hits, false, saved, total, cs, ct = replay(rows, tol_d, tol_s, tol_f, tol_v, consec)
            print(f"  d {tol_d:.0e} s {tol_s:.0e} f {tol_f:.0e} v {tol_v:.0e} x{consec}: "
                  f"hits {hits}, false {len(false)}, iterations saved {saved} of {total}, "
                  f"CPU ~{cs:.1f} of {ct:.1f} s" + (f"  FALSE {false[:3]}" if false else ""))
    if args.json and args.mode != "replay":
        args.json.write_text(json.dumps(rows))


if __name__ == "__main__":
    main()
