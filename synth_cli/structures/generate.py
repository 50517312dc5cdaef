"""Regenerate the lists in structures/: `python -m synth_cli.structures.generate`.

Writes structures/<DOF>.json (the output of `synth structures DOF --format json`) and
structures/<DOF>_rules.tsv (name, rank, the rule outcome of each structure in words).
"""

from __future__ import annotations

import sys

from ..dof import TaskDoF
from .enumerate import enumerate_structures, signature_of
from .render import DATA_DIR, json_text
from .rules import describe


def rules_text(dof: TaskDoF) -> str:
    lines = ["# name\trank\trule outcome (relations of consecutive revolute axes: = parallel, "
             "| perpendicular, ~ general; placement of each prismatic joint)"]
    for s in enumerate_structures(dof, include_rank_deficient=True):
        rank = "deficient" if s.rank_deficient else "full"
        lines.append(f"{s.name}\t{rank}\t{describe(signature_of(s))}")
    return "\n".join(lines) + "\n"


def expected_files() -> dict[str, str]:
    out = {}
    for dof in TaskDoF:
        out[f"{dof.value}.json"] = json_text(dof)
        out[f"{dof.value}_rules.tsv"] = rules_text(dof)
    return out


def main() -> int:
    DATA_DIR.mkdir(exist_ok=True)
    for name, text in expected_files().items():
        (DATA_DIR / name).write_text(text)
        print(f"wrote structures/{name}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
