"""Regenerate the lists in structures/: `python -m synth_cli.structures.generate`.

Writes structures/<DOF>.json (the output of `synth structures DOF --format json`) and
structures/<DOF>_rules.tsv (name, rank, the rule outcome in words, the compact MDH of every
structure, rank-deficient ones included). Names: where ../shared/reference/serroblib-2018/ is
present, each structure is matched to the reference library by signature and takes the
library's name, the others get synth-own names (naming.py); without it the names already in
the committed lists are kept. At run time the names are read back from these files.
"""

from __future__ import annotations

import sys

from ..dof import TaskDoF
from . import library
from .enumerate import _enumerate, select, structures_named
from .naming import committed_source, library_source
from .render import DATA_DIR, joint_text, json_text
from .rules import describe


def rules_text(everything, dof: TaskDoF) -> str:
    lines = ["# name\trank\trule outcome (relations of consecutive revolute axes: = parallel, "
             "| perpendicular, ~ general; placement of each prismatic joint)\t"
             "MDH per joint type[beta,alpha,theta]"]
    for s, row in zip(everything, _enumerate(dof)):
        rank = "deficient" if s.rank_deficient else "full"
        lines.append(f"{s.name}\t{rank}\t{describe(row[2])}\t{joint_text(s)}")
    return "\n".join(lines) + "\n"


def expected_files(source: str = "committed") -> dict[str, str]:
    """File name -> text; names from the committed lists or (source='library') the library."""
    out = {}
    for dof in TaskDoF:
        names = library_source(dof) if source == "library" else committed_source(dof)
        everything = structures_named(dof, names)
        out[f"{dof.value}.json"] = json_text(select(everything, dof))
        out[f"{dof.value}_rules.tsv"] = rules_text(everything, dof)
    return out


def main() -> int:
    source = "library" if library.available() else "committed"
    if source == "committed":
        print(f"{library.LIBRARY_DIR} absent: keeping the committed names", file=sys.stderr)
    DATA_DIR.mkdir(exist_ok=True)
    for name, text in expected_files(source).items():
        (DATA_DIR / name).write_text(text)
        print(f"wrote structures/{name}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
