"""The reference library's lists of 2018 (../shared/reference/serroblib-2018/), read only by the
generator (`python -m synth_cli.structures.generate`) and by tests, never at run time.

Each entry becomes (name, flags, template); the template is a tuple of `Spec` (type, beta,
alpha, theta of a prismatic joint; FREE for a symbol), comparable with synth's templates by
their relation signature.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..chain import parse_angle
from ..dof import TaskDoF
from ..errors import CatalogError
from .kinematics import FREE, Spec

SHARED_DIR = Path(os.environ.get("SYNTH_SHARED",
                                  Path(__file__).resolve().parents[3] / "shared"))
LIBRARY_DIR = SHARED_DIR / "reference" / "serroblib-2018"
FILES = {TaskDoF.PLANAR: "structures_3J_2T1R_mdh.tsv",
         TaskDoF.SCHOENFLIES: "structures_4J_3T1R_mdh.tsv",
         TaskDoF.GENERAL: "structures_6J_3T3R_mdh.tsv"}


def available() -> bool:
    return all((LIBRARY_DIR / f).is_file() for f in FILES.values())


def _angle(text: str):
    x = parse_angle(text)
    return FREE if x is None else x


def load(dof: TaskDoF) -> list[tuple[str, str, tuple[Spec, ...]]]:
    """(name, flags, template) of every library entry for the task, in file order."""
    path = LIBRARY_DIR / FILES[dof]
    if not path.is_file():
        raise CatalogError(f"{path}: reference list missing")
    out = []
    for k, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip() or line.startswith("#"):
            continue
        fields = line.split("\t")
        cols = [c.split(";") for c in fields[3:]]
        if len(cols) != dof.n_joints or any(len(c) != 8 for c in cols):
            raise CatalogError(f"{path}: line {k}: expected {dof.n_joints} joints "
                               "type;beta;b;alpha;a;theta;d;offset")
        template = tuple(Spec(c[0], _angle(c[1]), _angle(c[3]),
                              _angle(c[5]) if c[0] == "P" else 0.0) for c in cols)
        out.append((fields[0], fields[2], template))
    return out
