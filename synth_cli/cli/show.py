"""`synth show RESULTS`: the ranking, or one structure in detail."""

from __future__ import annotations

import json
import math

import click
import numpy as np

from .options import fmt_option, results_argument


def ranking_table(rows) -> str:
    """rows: (name, status, objective, message), best first."""
    lines = [f"{'rank':>4}  {'structure':<16}{'status':<12}{'objective':>14}  message",
             "-" * 72]
    for k, (name, status, objective, message) in enumerate(rows, 1):
        obj = f"{objective:14.6g}" if math.isfinite(objective) else f"{'-':>14}"
        lines.append(f"{k:>4}  {name:<16}{status:<12}{obj}  {message}")
    return "\n".join(lines)


def _detail(r) -> dict:
    out = {"name": r.name, "status": r.status.value, "message": r.message,
           "objective": r.objective, "objectives": r.objectives, "timings_s": r.timings_s,
           "attempts": r.attempts, "structure": r.structure}
    if r.rho is not None:
        out["rho"] = dict(zip(r.rho_names, map(float, np.ravel(r.rho))))
    if r.base is not None:
        out["base"] = np.asarray(r.base).tolist()
    if r.motor:
        joints = []
        for i, (m, g) in enumerate(zip(r.motor, r.gear)):
            entry = {"joint": i + 1, "motor": m, "gear": g}
            if r.rotor_inertia_kgm2 is not None:
                entry["rotor_inertia_kgm2"] = float(r.rotor_inertia_kgm2[i])
            if r.tau is not None:
                entry["max_abs_tau"] = float(np.abs(r.tau[:, i]).max())
            if r.qd is not None:
                entry["max_abs_qd"] = float(np.abs(r.qd[:, i]).max())
            for key, margin in r.margins.items():
                entry[f"margin_{key}"] = float(np.ravel(margin)[i]) \
                    if np.size(margin) == len(r.motor) else np.ravel(margin).tolist()
            joints.append(entry)
        out["joints"] = joints
    return out


@click.command()
@results_argument
@fmt_option
@click.option("--structure", "name", default=None, help="Show this structure in detail.")
def show(results, fmt, name):
    """Show the ranking of RESULTS, or one structure in detail."""
    from ..results import ResultsReader

    reader = ResultsReader(results)
    if name is None:
        rows = []
        for n, status, objective in reader.ranking:
            rows.append((n, status, objective, reader.structure(n).message))
        if fmt == "json":
            click.echo(json.dumps([{"name": n, "status": s,
                                    "objective": o if math.isfinite(o) else None, "message": m}
                                   for n, s, o, m in rows], indent=2))
        else:
            click.echo(ranking_table(rows))
        return
    detail = _detail(reader.structure(name))
    if fmt == "json":
        if not math.isfinite(detail["objective"]):
            detail["objective"] = None
        click.echo(json.dumps(detail, indent=2, default=float))
        return
    lines = [f"{detail['name']}: {detail['status']}  objective {detail['objective']:.6g}"
             if math.isfinite(detail["objective"]) else f"{detail['name']}: {detail['status']}",
             f"  {detail['message']}" if detail["message"] else ""]
    for key, value in detail.get("rho", {}).items():
        lines.append(f"  rho {key:<12} {value: .6f}")
    for j in detail.get("joints", []):
        extras = "  ".join(f"{k}={v:.3g}" for k, v in j.items()
                           if isinstance(v, float))
        lines.append(f"  joint {j['joint']}: motor {j['motor']}, gear {j['gear']}  {extras}")
    for stage, seconds in detail["timings_s"].items():
        lines.append(f"  time {stage:<20} {seconds:8.3f} s")
    click.echo("\n".join(line for line in lines if line))
