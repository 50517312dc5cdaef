"""`synth show RESULTS`: the ranking, or one structure in detail."""

from __future__ import annotations

import json
import math

import click
import numpy as np

from .options import fmt_option, results_argument
from .parts import parts_detail, parts_tables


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
                entry["rms_tau"] = float(np.sqrt(np.mean(r.tau[:, i] ** 2)))
            if r.qd is not None:
                entry["max_abs_qd"] = float(np.abs(r.qd[:, i]).max())
            # use of the drive's joint-side limits (efficiency not included; the margins are
            # the selection's own constraint values, efficiency and power flow included)
            for use, (value, limit) in {"use_peak_torque": ("max_abs_tau", "peak_torque"),
                                        "use_rated_torque": ("rms_tau", "rated_torque"),
                                        "use_max_speed": ("max_abs_qd", "max_speed")}.items():
                lim = r.limits.get(limit)
                if value in entry and lim is not None and np.size(lim) == len(r.motor):
                    entry[use] = entry[value] / float(np.ravel(lim)[i])
            for key, margin in r.margins.items():
                entry[f"margin_{key}"] = float(np.ravel(margin)[i]) \
                    if np.size(margin) == len(r.motor) else np.ravel(margin).tolist()
            joints.append(entry)
        out["joints"] = joints
    out.update(parts_detail(r))
    if r.bodies:
        out["bodies"] = r.bodies
    if r.clearance_min_m is not None and len(r.clearance_pairs):
        order = np.argsort(r.clearance_min_m)
        out["clearances"] = [{"body": r.clearance_pairs[k][0], "other": r.clearance_pairs[k][1],
                              "min_clearance_m": float(r.clearance_min_m[k]),
                              "sample": int(r.clearance_sample[k])} for k in order]
    return out


def clearance_lines(detail: dict, count: int = 5) -> list[str]:
    """The tightest clearances of the final design (smallest first)."""
    rows = detail.get("clearances", [])
    if not rows:
        return []
    lines = [f"  tightest clearances ({len(rows)} checked pairs, final radii):"]
    for c in rows[:count]:
        lines.append(f"    {c['body']:<10} - {c['other']:<24} {1000 * c['min_clearance_m']:8.1f} mm"
                     f"  at sample {c['sample']}")
    return lines


def _pct(j: dict, key: str) -> str:
    return f"{100 * j[key]:5.0f}%" if key in j else f"{'-':>6}"


def drive_table(joints: list[dict]) -> str:
    """Per joint: motor and gear, then the largest |tau|, the RMS tau and the largest |qd|,
    each with its share of the drive's joint-side limit, and the tightest selection margin."""
    width = max(len(f"{j['motor']} + {j['gear']}") for j in joints)
    head = (f"  {'joint':<6}{'drive':<{width}}  {'max|tau|':>9} {'peak':>6}  {'rms tau':>8} "
            f"{'rated':>6}  {'max|qd|':>8} {'speed':>6}  tightest margin")
    lines = [head, "  " + "-" * (len(head) - 2)]
    for j in joints:
        margins = {k[len("margin_"):]: v for k, v in j.items()
                   if k.startswith("margin_") and isinstance(v, float) and math.isfinite(v)}
        tight = min(margins, key=margins.get) if margins else None
        lines.append(
            f"  {j['joint']:<6}{j['motor'] + ' + ' + j['gear']:<{width}}  "
            f"{j.get('max_abs_tau', math.nan):9.3g} {_pct(j, 'use_peak_torque')}  "
            f"{j.get('rms_tau', math.nan):8.3g} {_pct(j, 'use_rated_torque')}  "
            f"{j.get('max_abs_qd', math.nan):8.3g} {_pct(j, 'use_max_speed')}  "
            + (f"{tight} {margins[tight]:.3g}" if tight else ""))
    lines.append("  (N m or N, rad/s or m/s; % of the drive's joint-side limit; margins: "
                 "1 - use of each selection constraint)")
    return "\n".join(lines)


@click.command()
@results_argument
@fmt_option
@click.option("--structure", "name", default=None, help="Show this structure in detail.")
@click.option("--pareto", is_flag=True,
              help="The Pareto front of a multi-objective run: of --structure, or across all "
                   "structures.")
def show(results, fmt, name, pareto):
    """Show the ranking of RESULTS, or one structure in detail."""
    from ..results import ResultsReader

    reader = ResultsReader(results)
    if pareto:
        from .show_pareto import show_pareto

        click.echo(show_pareto(reader, name, fmt))
        return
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
    result = reader.structure(name)
    detail = _detail(result)
    if result.accuracy is not None:
        from .show_accuracy import accuracy_detail
        detail["accuracy"] = accuracy_detail(result.accuracy)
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
    joints = detail.get("joints", [])
    if joints:
        lines.append(drive_table(joints))
    lines += parts_tables(detail)
    if result.accuracy is not None:
        from .show_accuracy import accuracy_lines
        lines += accuracy_lines(result.accuracy)
    lines += clearance_lines(detail)
    for stage, seconds in detail["timings_s"].items():
        lines.append(f"  time {stage:<20} {seconds:8.3f} s")
    click.echo("\n".join(line for line in lines if line))
