"""Cheap-infeasibility and early-stop policies of the loop-2 multistart, measured on one run
(not a test).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/multistart_policies.py \
        --task tasks/handling_3t3r.yaml --limit 40 --json /tmp/policies.json

Every structure (as in benchmarks/loop2.py: the hand-made one plus `--limit` evenly spaced
enumerated ones) is solved once with every start (fallback starts included: `fallback_starts:
2`, as before they were switched off). The IPOPT runs are recorded in order; each policy is
then replayed on the records, so all policies are compared on the same runs:

- `no-fallback`: a structure whose starts are all unscreened is infeasible without IPOPT;
- `same-failure-F`: stop when the first F starts all failed with the same IPOPT status;
- `distinct-K`: stop once K distinct converged optima (objectives 1e-4 apart) were found.

A replayed structure is feasible when a start inside its prefix produced one of the final
candidates (conservative: an optimum outside the final K is not counted), its best objective
the best candidate inside the prefix. CPU per start: `time.process_time` around the solver.

Measured 2026-12-15 (load ~10, docs/performance.md): 2T1R 11 and 3T1R 36 structures never use
a fallback start and keep every status under every policy but "distinct-2"; 3T3R `--limit 30`
(31 structures): IPOPT CPU 178.1 s with all starts, 150.8 s without the fallback starts (8
structures, all infeasible either way), 145.3 / 158.4 / 162.2 s for same-failure-2/3/4 (all
31/31 statuses, no optimum worse), distinct-2/3/4 change statuses or optima (7 / 3 / 1 worse,
up to 9 %).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from loop2 import structures_for  # noqa: E402

from synth_cli.kinematics import multistart, synthesize  # noqa: E402
from synth_cli.task import build_trajectory, load_task  # noqa: E402

DISTINCT = 1e-4
IPD = "Infeasible_Problem_Detected"


def _pipeline_rng(task, structure) -> np.random.Generator:
    """Loop 2's generator of the structure in `synth run` (pipeline/job.py)."""
    from synth_cli.pipeline.job import structure_seed

    return np.random.default_rng(structure_seed(task.seed, structure.name).spawn(2)[0])


def record_runs(task_path: Path, limit: int | None, fallback: int | None = 2,
                pipeline_seeds: bool = False) -> list[dict]:
    task = load_task(task_path)
    # every start is run: the task's own early stops are off while recording
    solver = dataclasses.replace(task.solver, stop_after_failures=0, stop_after_infeasible=0)
    if fallback is not None:
        solver = dataclasses.replace(solver, fallback_starts=fallback)
    task = dataclasses.replace(task, solver=solver)
    traj = build_trajectory(task)
    cpu: list[float] = []
    steps: list[int] = []
    real = multistart.solve_start

    def timed_start(*args, **kw):  # one start's IPOPT steps (kinematics/activeset.py)
        t0 = time.process_time()
        out = real(*args, **kw)
        cpu.append(time.process_time() - t0)
        steps.append(out.steps)
        return out
    multistart.solve_start = timed_start
    rows = []
    for i, structure in enumerate(structures_for(task.dof, limit)):
        cpu.clear()
        steps.clear()
        t0 = time.process_time()
        rng = _pipeline_rng(task, structure) if pipeline_seeds else \
            np.random.default_rng([task.seed, i])
        res = synthesize(structure, task, rng, trajectory=traj)
        total = time.process_time() - t0
        cands = [c.objectives.total for c in res.candidates]
        # an infeasible structure whose starts carried clearance rows ran again without them
        # (multistart.CARRY_ROWS): its records are the second run's, the CPU of both counts
        # (the first run's starts are charged to the first record)
        extra = len(cpu) - len(res.starts)
        cpu_s = list(cpu[extra:])
        if extra and cpu_s:
            cpu_s[0] += sum(cpu[:extra])
        starts = [{"status": s.status.value, "converged": s.status.converged,
                   "objective": s.objective, "screened": s.screened, "iterations": s.iterations,
                   "steps": k, "cpu_s": c}
                  for s, c, k in zip(res.starts, cpu_s, steps[extra:])]
        rows.append({"structure": structure.name, "feasible": res.feasible,
                     "reason": res.reason, "candidates": cands, "starts": starts,
                     "cpu_s": total, "rerun": extra > 0})
        print(f"  {structure.name:<14} {total:6.2f} s cpu  feasible={res.feasible} "
              f"{''.join('+' if s['converged'] else '-' for s in starts)}"
              + ("" if not starts or starts[0]["screened"] else " (fallback)"), flush=True)
    multistart.solve_start = real
    return rows


def _produces_candidate(start, cands) -> float | None:
    if not start["converged"]:
        return None
    for c in cands:
        if abs(start["objective"] - c) <= 1e-9 * (1 + abs(c)):
            return c
    return None


def replay(row: dict, policy: str) -> tuple[bool, float | None, float]:
    """(feasible, best objective, IPOPT CPU s spent) of `row` under `policy`."""
    starts, cands = row["starts"], row["candidates"]
    if policy == "no-fallback" and starts and not starts[0]["screened"]:
        return False, None, 0.0
    stop = len(starts)
    if policy.startswith("same-failure-"):
        f = int(policy.rsplit("-", 1)[1])
        head = starts[:f]
        if len(head) == f and not any(s["converged"] for s in head) \
                and len({s["status"] for s in head}) == 1:
            stop = f
    elif policy.startswith("infeasible-"):  # the first F all Infeasible_Problem_Detected
        f = int(policy.rsplit("-", 1)[1])
        head = starts[:f]
        if len(head) == f and all(s["status"] == IPD for s in head):
            stop = f
    elif policy.startswith("ipd-before-ok-"):  # F infeasible starts before any converged one
        f, seen = int(policy.rsplit("-", 1)[1]), 0
        for j, s in enumerate(starts):
            if s["converged"]:
                break
            seen += s["status"] == IPD
            if seen == f:
                stop = j + 1
                break
    elif policy.startswith("distinct-"):
        k, seen = int(policy.rsplit("-", 1)[1]), []
        for j, s in enumerate(starts):
            if s["converged"] and not any(abs(s["objective"] - v) <= DISTINCT * (1 + abs(v))
                                          for v in seen):
                seen.append(s["objective"])
                if len(seen) == k:
                    stop = j + 1
                    break
    prefix = starts[:stop]
    found = [c for c in (_produces_candidate(s, cands) for s in prefix) if c is not None]
    return bool(found), (min(found) if found else None), sum(s["cpu_s"] for s in prefix)


POLICIES = ["all", "no-fallback", "same-failure-2", "same-failure-3", "same-failure-4",
            "infeasible-1", "infeasible-2", "infeasible-3", "infeasible-4",
            "ipd-before-ok-2", "ipd-before-ok-3",
            "distinct-2", "distinct-3", "distinct-4"]


def summarize(rows: list[dict]) -> dict:
    out = {}
    base = {r["structure"]: replay(r, "all") for r in rows}
    for policy in POLICIES:
        agree = worse = stopped = 0
        worst = 0.0
        spent = 0.0
        changed = []
        for r in rows:
            feas, best, cpu = replay(r, policy)
            spent += cpu
            b_feas, b_best, b_cpu = base[r["structure"]]
            agree += feas == b_feas
            stopped += cpu < b_cpu
            if feas != b_feas:
                changed.append(r["structure"])
            if feas and b_feas and best > b_best * (1 + 1e-9):
                worse += 1
                worst = max(worst, (best - b_best) / abs(b_best))
        out[policy] = {"status_agree": agree, "structures": len(rows),
                       "best_worse": worse, "worst_rel": worst, "ipopt_cpu_s": spent,
                       "stopped": stopped, "changed": changed}
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", action="append", required=True)
    parser.add_argument("--limit", type=int, default=None)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--fallback-starts", type=int, default=2,
                        help="fallback starts while recording (-1: the task's own)")
    parser.add_argument("--replay", type=Path, help="replay the runs of an earlier --json")
    parser.add_argument("--pipeline-seeds", action="store_true",
                        help="each structure's loop-2 generator of `synth run` (its round 1)")
    args = parser.parse_args()
    out = []
    earlier = {t["task"]: t["rows"] for t in json.loads(args.replay.read_text())} \
        if args.replay else {}
    for task in args.task:
        print(f"== {task}", flush=True)
        rows = earlier.get(task) or record_runs(
            Path(task), args.limit, None if args.fallback_starts < 0 else args.fallback_starts,
            args.pipeline_seeds)
        summary = summarize(rows)
        for policy, s in summary.items():
            print(f"  {policy:<15} status {s['status_agree']}/{s['structures']}, best worse "
                  f"{s['best_worse']} (max {s['worst_rel']:.2e}), IPOPT CPU "
                  f"{s['ipopt_cpu_s']:.1f} s, stopped {s['stopped']}"
                  + (f", changed {' '.join(s['changed'])}" if s["changed"] else ""), flush=True)
        out.append({"task": task, "summary": summary, "rows": rows})
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
