"""Cross-check against the reference library's lists of 2018 (skipped without ../shared)."""

import os
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

from synth_cli.chain import parse_angle
from synth_cli.dof import TaskDoF
from synth_cli.structures import enumerate_structures
from synth_cli.structures.enumerate import _enumerate, _world
from synth_cli.structures.equivalence import signatures
from synth_cli.structures.kinematics import FREE, Spec

SHARED = Path(os.environ.get("SYNTH_SHARED", Path(__file__).resolve().parents[2] / "shared"))
LIB = SHARED / "reference" / "serroblib-2018"
FILES = {TaskDoF.PLANAR: "structures_3J_2T1R_mdh.tsv",
         TaskDoF.SCHOENFLIES: "structures_4J_3T1R_mdh.tsv",
         TaskDoF.GENERAL: "structures_6J_3T3R_mdh.tsv"}
pytestmark = pytest.mark.skipif(not LIB.is_dir(), reason="reference lists (../shared) absent")

# library entries with a general angle inside a block our rules keep fixed (README: coverage)
KNOWN_MISSING = {"S6PRPPRR3", "S6PRRPPR4", "S6RPPPRR3", "S6RPPPRR4", "S6RPPPRR5", "S6RPPRPR4",
                 "S6RPPRRP4", "S6RPPRRR4", "S6RPRPPR4", "S6RRPPPR1", "S6RRPPPR4", "S6RRPPPR5",
                 "S6RRPPRP4", "S6RRPPRR8", "S6RRRPPR9"}


def _val(text):
    x = parse_angle(text)
    return FREE if x is None else x


def load(dof):
    out = []
    for line in (LIB / FILES[dof]).read_text().splitlines():
        if line.startswith("#"):
            continue
        f = line.split("\t")
        js = [c.split(";") for c in f[3:]]
        specs = tuple(Spec(j[0], _val(j[1]), _val(j[3]), _val(j[5]) if j[0] == "P" else 0.0)
                      for j in js)
        out.append((f[0], f[2], specs))
    return out


def library(dof):
    by_seq = defaultdict(list)
    for e in load(dof):
        by_seq["".join(s.type for s in e[2])].append(e)
    sig = {}
    for es in by_seq.values():
        for e, s in zip(es, signatures([e[2] for e in es], np.random.default_rng(1), _world(dof))):
            sig[e[0]] = (s, e[1], e[2])
    return sig


@pytest.mark.parametrize("dof", [TaskDoF.PLANAR, TaskDoF.SCHOENFLIES])
def test_small_lists_equal_structure_by_structure(dof):
    lib = library(dof)
    rows = _enumerate(dof)
    assert {r[2] for r in rows} == {v[0] for v in lib.values()}
    mdh = {r[2]: r[1] for r in rows}
    assert all(mdh[s] == specs for s, _, specs in lib.values())     # even the same writing
    merged = enumerate_structures(dof, merge_base_twins=True)
    twins = {n for n, v in lib.items() if "base-isomorph-removed" in v[1]}
    assert len(merged) == len(lib) - len(twins)


def test_general_coverage():
    lib = library(TaskDoF.GENERAL)
    rows = _enumerate(TaskDoF.GENERAL)
    status = {r[2]: r[3].value for r in rows}
    full = {n for n, v in lib.items() if "numrank=6" in v[1]}
    deficient = {n for n, v in lib.items() if "numrank=5" in v[1]}
    assert len(full) == 309 and len(deficient) == 20
    missing = {n for n in full if status.get(lib[n][0]) != "ok"}
    assert missing == KNOWN_MISSING
    assert all(status.get(lib[n][0]) == "rank-deficient" for n in deficient)
    # where covered, the MDH writing is the library's
    mdh = {r[2]: r[1] for r in rows}
    assert all(mdh[lib[n][0]] == lib[n][2] for n in full - missing)
