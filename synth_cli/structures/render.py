"""Text renderings of structures: the table of `synth structures` and the generated lists."""

from __future__ import annotations

import json
import math
from pathlib import Path

from .record import Structure

DATA_DIR = Path(__file__).resolve().parents[2] / "structures"


def entry_text(value) -> str:
    if isinstance(value, str):
        return value
    k = value / (math.pi / 2)
    if abs(k - round(k)) < 1e-12:
        return {0: "0", 1: "pi/2", 2: "pi", -1: "-pi/2", -2: "-pi"}.get(round(k), f"{value:g}")
    return f"{value:g}"


def joint_text(structure: Structure) -> str:
    """Compact MDH: per joint type[beta,alpha,theta] (b = 0; a, d as in the JSON)."""
    out = []
    for i, j in enumerate(structure.joints, start=1):
        th = "q" if j.type.value == "R" else entry_text(j.theta)
        out.append(f"{j.type.value}[{entry_text(j.beta)},{entry_text(j.alpha)},{th}]")
    return " ".join(out)


def table_lines(found: tuple[Structure, ...]) -> list[str]:
    head = f"{'name':<14}{'ee_dof':<8}{'rank':<6}{'MDH per joint: type[beta,alpha,theta]':<66} free"
    lines = [head, "-" * (len(head) + 20)]
    for s in found:
        rank = "def" if s.rank_deficient else "full"
        lines.append(f"{s.name:<14}{s.ee_dof:<8}{rank:<6}{joint_text(s):<66} {' '.join(s.free)}")
    lines.append(f"{len(found)} structures")
    return lines


def json_text(found: tuple[Structure, ...]) -> str:
    """Exactly what `synth structures DOF --format json` prints for these (plus newline)."""
    return json.dumps([s.to_json() for s in found], indent=1) + "\n"
