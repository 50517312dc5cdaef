"""Loop 2's active-set steps with bodies, per IPOPT solve, under several settings (not a test).

    OPENBLAS_NUM_THREADS=1 SYNTH_CACHE_DIR=/tmp/x/cache .venv/bin/python \
        benchmarks/rows_steps.py --task tasks/handling_3t3r.yaml --limit 16 --json /tmp/x/s.jsonl \
        '{"name": "mu4", "rows": {"ipopt.mu_init": 1e-4}}' \
        '{"name": "nocarry", "set": {"multistart.CARRY_ROWS": false}}'
    .venv/bin/python benchmarks/rows_steps.py --summary /tmp/x/s.jsonl

Every structure of `benchmarks/loop2.py`'s sample (`--limit`, the same seeds: the index in
`structures_for`) runs round 1 of loop 2 with the task's bodies once per setting, the settings
interleaved per structure and their order alternating from one structure to the next (the
machine drifts). A setting is a JSON object: "name", "rows" (entries merged into
`nlp.ROWS_IPOPT`, the IPOPT options of the NLPs with clearance rows or separating planes; a
null value removes an entry) and "set" ("module.NAME": value for module constants of
synth_cli.kinematics, e.g. "multistart.CARRY_ROWS"); "bodies": false runs the task without
bodies and environment (`benchmarks/loop2.py --bodies off`, for the cost of the same
structures without them); the baseline "base" (the code as it is)
always runs. The structure's problem is built once; before each run its solvers are dropped
(built again with the run's options; the keypoint functions and their compiled code are kept).

Each IPOPT solve of a start (`activeset.solve_start`'s steps) is recorded: its kind ("free":
the NLP without rows; "known": the first solve of a start that begins with the rows earlier
starts needed; "round": a solve with the active rows after a violated result; "full": every
row), the separating-plane units (pairs) and rows in it, its iterations, CPU
(`time.process_time`), return status, iterations with an inertia correction (IPOPT's
regularization_size > 0) and objective evaluations (line-search trials). `--summary` prints,
per setting, a table of the steps by kind (solves, iterations, CPU, ms per iteration, solves at
the iteration cap and their CPU, inertia corrections) and a comparison against "base": CPU
(synthesize) and iterations in all, status changes, best objectives better / worse / equal
(relative 1e-6) with the largest differences.
"""

from __future__ import annotations

import argparse
import collections
import importlib
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from synth_cli.kinematics import multistart, nlp, problems, synthesize
from synth_cli.task import build_trajectory, load_task

sys.path.insert(0, str(Path(__file__).resolve().parent))
from loop2 import structures_for, without_bodies  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SOLVERS = ("nlp", "nlp_free", "_subsets", "_specs", "_solver_g", "warm_solver",
           "warm_solver_free")
BASE = {"name": "base"}
CAP = "Maximum_Iterations_Exceeded"


class _Traced:
    """An IPOPT solver that records each call into `sink` (a list of step dicts)."""

    def __init__(self, solver, kind: str, sink: list, planes: int = 0, rows: int = 0):
        self.solver, self.kind, self.sink, self.planes, self.rows = solver, kind, sink, planes, rows

    def __call__(self, **kw):
        c0 = time.process_time()
        sol = self.solver(**kw)
        cpu = time.process_time() - c0
        st = self.solver.stats()
        trace = st.get("iterations", {})
        reg = trace.get("regularization_size", [])
        self.sink.append({"kind": self.kind, "planes": self.planes, "rows": self.rows,
                          "iterations": int(st["iter_count"]), "cpu_s": cpu,
                          "status": st["return_status"],
                          "inertia": int(sum(r > 0 for r in reg)),
                          "f_evals": int(st.get("n_call_nlp_f", 0)),
                          "callbacks_s": {k[11:]: float(v) for k, v in st.items()
                                          if k.startswith("t_proc_nlp_")},
                          "end": {k: float(trace[k][-1]) for k in ("inf_pr", "inf_du", "mu")
                                  if trace.get(k)}})
        if st["return_status"] == CAP:  # the whole path of a solve at the iteration cap
            self.sink[-1]["path"] = {k: [float(v) for v in trace.get(k, [])] for k in (
                "obj", "inf_pr", "inf_du", "mu", "alpha_pr", "regularization_size")}
        return sol

    def stats(self):
        return self.solver.stats()


class _Proxy:
    """The problem as `activeset.solve_start` sees it, with traced solvers."""

    def __init__(self, problem, sink: list, known: bool):
        self._p, self._sink, self._known = problem, sink, known

    def __getattr__(self, name):
        return getattr(self._p, name)

    def _kind(self, default: str) -> str:
        if self._known and not self._sink:
            return "known"
        return default

    @property
    def nlp_free(self):
        solver, terms, lbg, ubg = self._p.nlp_free
        return _Traced(solver, "free", self._sink), terms, lbg, ubg

    @property
    def warm_solver_free(self):
        return _Traced(self._p.warm_solver_free, "free", self._sink)

    @property
    def nlp(self):
        solver, terms, lbg, ubg = self._p.nlp
        return (_Traced(solver, "full", self._sink, rows=self._p.rowfns.n_clearance), terms, lbg,
                ubg)

    @property
    def warm_solver(self):
        return _Traced(self._p.warm_solver, "full", self._sink, rows=self._p.rowfns.n_clearance)

    def nlp_rows(self, cols, warm=False):
        solver, lbg, ubg, planes = self._p.nlp_rows(cols, warm)
        kind = self._kind("round")
        unit = self._p.rowfns.plane_unit_of_row
        rows = sum(1 for c in cols if unit[c] < 0)
        return _Traced(solver, kind, self._sink, len(planes), rows), lbg, ubg, planes


def _traced_solve_start(original, starts: list):
    def solve_start(problem, kin, x0, *args, known=None, **kw):
        steps: list = []
        has = known is not None and bool(np.any(known))
        c0 = time.process_time()
        run = original(_Proxy(problem, steps, has), kin, x0, *args, known=known, **kw)
        starts.append({"known": has, "status": run.status, "iterations": run.iterations,
                       "cpu_s": time.process_time() - c0, "objective": run.objective,
                       "steps": steps})
        return run
    return solve_start


def _apply(setting: dict, rows0: dict, saved: dict) -> None:
    nlp.ROWS_IPOPT = {k: v for k, v in dict(rows0, **setting.get("rows", {})).items()
                      if v is not None}
    for key, value in setting.get("set", {}).items():
        mod_name, attr = key.rsplit(".", 1)
        mod = importlib.import_module(f"synth_cli.kinematics.{mod_name}")
        saved.setdefault(key, getattr(mod, attr))
        setattr(mod, attr, value)


def _restore(rows0: dict, saved: dict) -> None:
    nlp.ROWS_IPOPT = rows0
    for key, value in saved.items():
        mod_name, attr = key.rsplit(".", 1)
        setattr(importlib.import_module(f"synth_cli.kinematics.{mod_name}"), attr, value)


def sweep(task_path: Path, limit: int, names: list[str] | None, every: int,
          settings: list[dict], sink) -> None:
    task = load_task(task_path)
    traj = build_trajectory(task)
    free = without_bodies(task)
    rows0, original = nlp.ROWS_IPOPT, multistart.solve_start
    order = [BASE] + [s for s in settings if s["name"] != "base"]
    try:
        sample = list(enumerate(structures_for(task.dof, limit)))
        picked = [(i, s) for i, s in sample if (names and s.name in names)
                  or (not names and i % every == 0)]
        for j, (i, structure) in enumerate(picked):
            for setting in (order if j % 2 == 0 else order[::-1]):
                t = task if setting.get("bodies", True) else free
                problem, _, _ = problems.cached_problem(structure, t, traj)
                for attr in SOLVERS:
                    problem.__dict__.pop(attr, None)
                saved: dict = {}
                _apply(setting, rows0, saved)
                starts: list = []
                multistart.solve_start = _traced_solve_start(original, starts)
                try:
                    c0 = time.process_time()
                    r = synthesize(structure, t, np.random.default_rng([task.seed, i]),
                                   trajectory=traj)
                    cpu = time.process_time() - c0
                finally:
                    multistart.solve_start = original
                    _restore(rows0, saved)
                sink({"task": task.name, "structure": structure.name,
                      "setting": setting["name"], "cpu_s": cpu, "status": r.status.value,
                      "iterations": sum(s.iterations for s in r.starts),
                      "converged": sum(s.status.converged for s in r.starts),
                      "best": r.candidates[0].objectives.total if r.candidates else None,
                      "starts": starts})
            problems.clear()
    finally:
        nlp.ROWS_IPOPT, multistart.solve_start = rows0, original


def step_table(rows: list[dict]) -> None:
    """Per setting: the steps by kind."""
    by = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in rows:
        for st in r["starts"]:
            for s in st["steps"]:
                by[r["setting"]][s["kind"]].append(s)
    print(f"{'setting':<12}{'kind':<7}{'solves':>7}{'iters':>7}{'it/solve':>9}{'cpu s':>8}"
          f"{'ms/it':>7}{'capped':>7}{'cap s':>7}{'inertia %':>10}{'planes':>7}")
    for label, kinds in by.items():
        for kind in ("free", "known", "round", "full"):
            steps = kinds.get(kind, [])
            if not steps:
                continue
            its = sum(s["iterations"] for s in steps)
            cpu = sum(s["cpu_s"] for s in steps)
            cap = [s for s in steps if s["status"] == CAP]
            inertia = sum(s["inertia"] for s in steps)
            planes = statistics.mean(s["planes"] for s in steps)
            print(f"{label:<12}{kind:<7}{len(steps):>7}{its:>7}{its / len(steps):>9.1f}"
                  f"{cpu:>8.2f}{1000 * cpu / max(its, 1):>7.2f}{len(cap):>7}"
                  f"{sum(s['cpu_s'] for s in cap):>7.2f}{100 * inertia / max(its, 1):>9.1f}%"
                  f"{planes:>7.1f}")


def compare(rows: list[dict]) -> None:
    """Per setting against "base": CPU, iterations, statuses, best objectives."""
    by = collections.defaultdict(dict)
    for r in rows:
        by[r["setting"]][(r["task"], r["structure"])] = r
    base = by.get("base", {})
    print(f"{'setting':<12}{'n':>4}{'cpu s':>8}{'base':>8}{'cpu %':>7}{'iters':>7}{'base':>7}"
          f"{'status':>7}{'better':>7}{'worse':>6}{'equal':>6}{'rel med':>9}  largest")
    for label, runs in by.items():
        common = [k for k in runs if k in base]
        cpu, b_cpu = (sum(d[k]["cpu_s"] for k in common) for d in (runs, base))
        its, b_its = (sum(d[k]["iterations"] for k in common) for d in (runs, base))
        status = sum(runs[k]["status"] != base[k]["status"] for k in common)
        rel = {}
        for k in common:
            a, b = base[k]["best"], runs[k]["best"]
            if a is not None and b is not None:
                rel[k[1]] = (b - a) / abs(a)
        med = statistics.median(abs(v) for v in rel.values()) if rel else 0.0
        big = sorted(rel.items(), key=lambda kv: -abs(kv[1]))[:4]
        print(f"{label:<12}{len(common):>4}{cpu:>8.1f}{b_cpu:>8.1f}"
              f"{100 * (cpu / max(b_cpu, 1e-9) - 1):>+6.1f}%{its:>7}{b_its:>7}{status:>7}"
              f"{sum(v < -1e-6 for v in rel.values()):>7}{sum(v > 1e-6 for v in rel.values()):>6}"
              f"{sum(abs(v) <= 1e-6 for v in rel.values()):>6}{med:>9.1e}  "
              + " ".join(f"{s}:{v:+.1e}" for s, v in big if abs(v) > 1e-6))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("settings", nargs="*", help="settings (JSON), see the docstring")
    parser.add_argument("--task", type=Path, action="append",
                        help="task file (repeatable; default tasks/handling_3t3r.yaml)")
    parser.add_argument("--limit", type=int, default=16,
                        help="structures per task, evenly spaced as benchmarks/loop2.py")
    parser.add_argument("--structure", action="append", help="only these structure names")
    parser.add_argument("--every", type=int, default=1, help="every k-th structure of the sample")
    parser.add_argument("--json", type=Path, help="append one JSON row per run here")
    parser.add_argument("--summary", type=Path, nargs="+", help="summarize these JSON rows")
    args = parser.parse_args()
    if args.summary:
        rows = [json.loads(line) for p in args.summary for line in p.read_text().splitlines()]
        step_table(rows)
        compare(rows)
        return
    out = args.json.open("a") if args.json else None

    def sink(row):
        s = row
        print(f"  {s['structure']:<14}{s['setting']:<12} cpu {s['cpu_s']:6.2f} s, "
              f"{s['iterations']:5d} it, {s['status']}, best {s['best']}", flush=True)
        if out:
            out.write(json.dumps(row) + "\n")
            out.flush()

    settings = [json.loads(o) for o in args.settings]
    for task in args.task or [ROOT / "tasks/handling_3t3r.yaml"]:
        sweep(task, args.limit, args.structure, args.every, settings, sink)


if __name__ == "__main__":
    main()
