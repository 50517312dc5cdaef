"""`synth show RESULTS [--structure NAME] --pareto`: the Pareto fronts of a multi-objective
run, as a table or JSON (a helper of cli/show.py, not a command of its own)."""

from __future__ import annotations

import json

from ..errors import ConfigError
from ..pareto import unit


def _heading(objectives) -> str:
    return "".join(f"{f'{o} ({unit(o)})' if unit(o) else o:>14}" for o in objectives)


def _values(values) -> str:
    return "".join(f"{v:14.6g}" for v in values)


def _parts(row: dict) -> list[str]:
    lines = []
    for j, (m, g, t) in enumerate(zip(row["motor"], row["gear"], row["tubes"])):
        tube = "no tube" if t is None else \
            f"tube {1e3 * t['outer_diameter_m']:g} x {1e3 * t['wall_m']:g} mm"
        lines.append(f"        joint {j + 1}: {m} + {g}; link {j + 1}: {tube}")
    return lines


def front_table(name: str, front) -> str:
    rows = front.rows()
    lines = [f"{name}: Pareto front of {len(rows)} designs (by {front.objectives[0]})",
             f"{'#':>4}{_heading(front.objectives)}"]
    for k, row in enumerate(rows, 1):
        lines.append(f"{k:>4}{_values(row['objectives'].values())}")
        lines += _parts(row)
    return "\n".join(lines)


def global_rows(reader, g) -> list[dict]:
    fronts, out = {}, []
    for s, k in zip(g.structure, g.index):
        if s not in fronts:
            fronts[s] = reader.structure(s).pareto.rows()
        out.append({"structure": s, "index": int(k), **fronts[s][int(k)]})
    return out


def global_table(rows: list[dict], objectives) -> str:
    n = len({r["structure"] for r in rows})
    lines = [f"global Pareto front: {len(rows)} designs from {n} structure"
             f"{'s' if n > 1 else ''} (by {objectives[0]})",
             f"{'#':>4}  {'structure':<16}{_heading(objectives)}  row in its front"]
    for k, row in enumerate(rows, 1):
        lines.append(f"{k:>4}  {row['structure']:<16}{_values(row['objectives'].values())}"
                     f"  {row['index'] + 1}")
    return "\n".join(lines)


def _no_front(reader) -> ConfigError:
    objective = json.loads(reader.task_text).get("drivetrain", {}).get("objective", "mass")
    return ConfigError(f"{reader.path}: --pareto: no Pareto front in this file (the run's "
                       f"objective is {objective!r}; a front needs two, e.g. 'mass,energy')")


def show_pareto(reader, name: str | None, fmt: str) -> str:
    from ..results import Status

    if name is None:
        g = reader.global_front()
        if g is None:
            raise _no_front(reader)
        rows = global_rows(reader, g)
        return json.dumps(rows, indent=2) if fmt == "json" else global_table(rows, g.objectives)
    r = reader.structure(name)
    if r.status is not Status.OK:
        raise ConfigError(f"{reader.path}: structure {name} has no design ({r.status.value}: "
                          f"{r.message})")
    if r.pareto is None:
        raise _no_front(reader)
    return json.dumps(r.pareto.rows(), indent=2) if fmt == "json" else front_table(name, r.pareto)
