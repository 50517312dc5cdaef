"""The bench results as a JSON document (docs/bench-format.md) and as a readable table."""

from __future__ import annotations

import datetime as dt
import os
import platform
import sys

import numpy as np

from .. import __version__
from .run import BenchConfig, RobotResult, SweepResult
from .threads import blas_info, env_threads
from .timing import linear_fit

SCHEMA = "synth-bench/1"
PAPER = {"ratio_k100_nt1000": 0.30, "break_even_k": 5}


def _cpu() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def environment(cfg: BenchConfig) -> dict:
    import casadi
    import numpy

    try:
        import pinocchio
        pin_version = pinocchio.__version__
    except ImportError:
        pin_version = None
    return {"python": sys.version.split()[0], "platform": platform.platform(),
            "cpu": _cpu(), "cpu_count": os.cpu_count(), "synth": __version__,
            "numpy": numpy.__version__, "casadi": casadi.__version__, "pinocchio": pin_version,
            "threads": cfg.threads, "blas": blas_info(), "env": env_threads()}


def _series(stats) -> dict:
    return {"median_s": [s.median_s for s in stats], "min_s": [s.min_s for s in stats],
            "max_s": [s.max_s for s in stats]}


def robot_summary(r: RobotResult) -> dict:
    inv = np.array([s.median_s for s in r.stats["invdyn"]])
    ratios = {m: (np.array([s.median_s for s in st]) / inv).tolist()
              for m, st in r.stats.items() if m != "invdyn"}
    fit = {m: dict(zip(("fixed_s", "per_delta_s"),
                       linear_fit(r.iterations, [s.median_s for s in st])))
           for m, st in r.stats.items()}
    reg, inv_fit = fit["regmult"], fit["invdyn"]
    gain = inv_fit["per_delta_s"] - reg["per_delta_s"]
    model_k = (reg["fixed_s"] - inv_fit["fixed_s"]) / gain if gain > 0 else None
    measured_k = next((k for k, x in zip(r.iterations, ratios["regmult"]) if x <= 1.0), None)
    out = {"ratios": ratios, "fit": fit,
           "break_even_k": {"model": model_k, "measured": measured_k}}
    if "pinocchio" in r.stats:  # per-delta times at the largest k
        pin, bat = r.stats["pinocchio"][-1].median_s, r.stats["regmult_batched"][-1].median_s
        out["pinocchio_over_batched_per_delta"] = pin / bat
        out["pinocchio_per_delta_s"] = pin / r.iterations[-1]
    out["batched_per_delta_s"] = r.stats["regmult_batched"][-1].median_s / r.iterations[-1]
    return out


def _sweep_doc(sw: SweepResult) -> dict:
    inv = sw.stats["invdyn"]
    return {"robot": sw.robot, "samples": sw.samples, "iterations": sw.iterations,
            "invdyn_variants": sw.invdyn_variants,
            "agreement": {str(n): v for n, v in sw.agreement.items()},
            "methods": {m: {str(k): _series(v) for k, v in per_k.items()}
                        for m, per_k in sw.stats.items()},
            "ratios": {m: {str(k): [a.median_s / b.median_s for a, b in zip(per_k[k], inv[k])]
                           for k in sw.iterations}
                       for m, per_k in sw.stats.items() if m != "invdyn"}}


def headline(robots: list[RobotResult], sweep: SweepResult | None) -> dict:
    """The issue's targets, for the ratio robot (lwr) where measured."""
    name = sweep.robot if sweep else (robots[-1].robot if robots else None)
    out = {"robot": name, "paper": PAPER}
    r = next((x for x in robots if x.robot == name), None)
    if r is not None:
        s = robot_summary(r)
        if 100 in r.iterations:
            i = r.iterations.index(100)
            out["batched_over_invdyn_k100"] = s["ratios"]["regmult_batched"][i]
            out["regmult_over_invdyn_k100"] = s["ratios"]["regmult"][i]
            # ratio of the fastest repeats: robust against other load on a shared machine
            out["batched_over_invdyn_k100_min"] = (r.stats["regmult_batched"][i].min_s
                                                   / r.stats["invdyn"][i].min_s)
        out["regmult_break_even_k"] = s["break_even_k"]
        out["pinocchio_over_batched_per_delta"] = s.get("pinocchio_over_batched_per_delta")
    return out


def document(cfg: BenchConfig, robots, sweep, env: dict, command: str | None = None) -> dict:
    doc = {"schema": SCHEMA,
           "created": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
           "command": command,
           "config": {"robots": list(cfg.robots), "samples": cfg.samples,
                      "iterations": list(cfg.iterations), "repeats": cfg.repeats,
                      "threads": cfg.threads, "seed": cfg.seed, "layout": cfg.layout.value,
                      "protocol": cfg.protocol.value,
                      "pinocchio": cfg.pinocchio, "ratio_robot": cfg.ratio_robot,
                      "ratio_samples": list(cfg.ratio_samples),
                      "ratio_iterations": list(cfg.ratio_iterations)},
           "environment": env, "robots": {}, "ratio_sweep": None,
           "summary": headline(robots, sweep)}
    for r in robots:
        doc["robots"][r.robot] = {
            "dof": r.dof, "n_beta": r.n_beta, "regressor_nonzeros": list(r.nonzero),
            "samples": r.samples, "invdyn_variant": r.invdyn_variant,
            "agreement": r.agreement, "iterations": r.iterations,
            "methods": {m: _series(st) for m, st in r.stats.items()}, **robot_summary(r)}
    if sweep is not None:
        doc["ratio_sweep"] = _sweep_doc(sweep)
    return doc


def _ms(x: float) -> str:
    return f"{x * 1e3:9.3f}"


def text(doc: dict) -> str:
    """The document as a few readable tables (milliseconds, medians)."""
    env, cfg = doc["environment"], doc["config"]
    settings = ", ".join(f"{k}={v}" for k, v in env["env"].items() if v is not None)
    lines = [(f"synth bench: N_T = {cfg['samples']}, {cfg['repeats']} repeats, "
              f"{cfg['threads']} thread(s), layout {cfg['layout']}, "
              f"protocol {cfg['protocol']}"),
             f"BLAS {env['blas']['library']} threads={env['blas']['threads']}; env {settings}",
             ""]
    for name, r in doc["robots"].items():
        methods = list(r["methods"])
        lines.append(f"{name} (dof {r['dof']}, dim beta {r['n_beta']}, invdyn in "
                     f"{r['invdyn_variant']}): total ms (median) against k; agreement "
                     + ", ".join(f"{m} {v:.0e}" for m, v in r["agreement"].items()))
        lines.append(f"{'k':>6}" + "".join(f"{m:>17}" for m in methods)
                     + "".join(f"{m + '/inv':>22}" for m in r["ratios"]))
        for i, k in enumerate(r["iterations"]):
            lines.append(f"{k:>6}" + "".join(f"{_ms(r['methods'][m]['median_s'][i]):>17}"
                                             for m in methods)
                         + "".join(f"{r['ratios'][m][i]:>22.3f}" for m in r["ratios"]))
        be = r["break_even_k"]
        model = "-" if be["model"] is None else f"{be['model']:.2f}"
        extra = ""
        if "pinocchio_over_batched_per_delta" in r:
            extra = (f"; per delta: batched {r['batched_per_delta_s'] * 1e6:.1f} us, "
                     f"pinocchio {r['pinocchio_per_delta_s'] * 1e6:.0f} us "
                     f"({r['pinocchio_over_batched_per_delta']:.0f}x)")
        lines.append(f"  regmult breaks even at k = {model} (fit), first measured k "
                     f"{be['measured']}{extra}")
        lines.append("")
    sw = doc["ratio_sweep"]
    if sw:
        lines.append(f"{sw['robot']}: time ratio against invdyn by N_T")
        short = {"regmult": "regmult", "regmult_batched": "batched"}
        lines.append(f"{'N_T':>7}" + "".join(f"{f'{short.get(m, m)} k={k}':>17}"
                                             for m in sw["ratios"] for k in sw["iterations"]))
        for i, n in enumerate(sw["samples"]):
            lines.append(f"{n:>7}" + "".join(f"{sw['ratios'][m][str(k)][i]:>17.3f}"
                                             for m in sw["ratios"] for k in sw["iterations"]))
        lines.append("")
    s = doc["summary"]
    if "batched_over_invdyn_k100" in s:
        lines.append(f"{s['robot']}: regmult_batched/invdyn at k=100: "
                     f"{s['batched_over_invdyn_k100']:.3f} (medians; fastest repeats "
                     f"{s['batched_over_invdyn_k100_min']:.3f}; paper's RegMult: "
                     f"{PAPER['ratio_k100_nt1000']:.2f})")
    return "\n".join(lines)
