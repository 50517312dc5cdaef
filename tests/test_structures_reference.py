"""Cross-check against the reference library's lists of 2018 (skipped without ../shared)."""

from collections import defaultdict

import numpy as np
import pytest

from synth_cli.dof import TaskDoF
from synth_cli.structures import enumerate_structures, library
from synth_cli.structures.enumerate import _enumerate, _structures, _world
from synth_cli.structures.equivalence import signatures
from synth_cli.structures.generate import expected_files
from synth_cli.structures.render import DATA_DIR

pytestmark = pytest.mark.skipif(not library.available(), reason="reference lists (../shared) absent")


def reference(dof):
    """name -> (signature, flags, template), signatures drawn independently of naming.py."""
    by_seq = defaultdict(list)
    for e in library.load(dof):
        by_seq["".join(s.type for s in e[2])].append(e)
    out = {}
    for es in by_seq.values():
        for e, s in zip(es, signatures([e[2] for e in es], np.random.default_rng(1), _world(dof))):
            out[e[0]] = (s, e[1], e[2])
    return out


@pytest.mark.parametrize("dof", [TaskDoF.PLANAR, TaskDoF.SCHOENFLIES])
def test_small_lists_equal_structure_by_structure(dof):
    lib = reference(dof)
    rows = _enumerate(dof)
    assert {r[2] for r in rows} == {v[0] for v in lib.values()}
    mdh = {r[2]: r[1] for r in rows}
    assert all(mdh[s] == specs for s, _, specs in lib.values())     # even the same writing
    merged = enumerate_structures(dof, merge_base_twins=True)
    twins = {n for n, v in lib.items() if "base-isomorph-removed" in v[1]}
    assert len(merged) == len(lib) - len(twins)


def test_general_full_coverage():
    """Every one of the library's 309 full-rank chains is emitted with full rank, its 20 rank-5
    chains are flagged rank-deficient; where emitted, even the MDH writing is the library's."""
    lib = reference(TaskDoF.GENERAL)
    rows = _enumerate(TaskDoF.GENERAL)
    status = {r[2]: r[3].value for r in rows}
    full = {n for n, v in lib.items() if "numrank=6" in v[1]}
    deficient = {n for n, v in lib.items() if "numrank=5" in v[1]}
    assert len(full) == 309 and len(deficient) == 20
    assert sorted(n for n in full if status.get(lib[n][0]) != "ok") == []
    assert all(status.get(lib[n][0]) == "rank-deficient" for n in deficient)
    mdh = {r[2]: r[1] for r in rows}
    assert all(mdh[lib[n][0]] == lib[n][2] for n in full | deficient)
    # the library has no pair of which one is a special case of the other
    by_seq = defaultdict(list)
    for s, _, t in lib.values():
        by_seq[s.types].append(s)
    assert not any(a is not b and a.refines(b) for g in by_seq.values() for a in g for b in g)


@pytest.mark.parametrize("dof", list(TaskDoF))
def test_library_names(dof):
    """Every structure that matches a library entry carries exactly its name (10 / 35 / 309 +
    the 20 rank-deficient); all others have synth-own names; the committed lists hold the
    names the generator assigns from the library."""
    lib = reference(dof)
    name_of = {v[0]: n for n, v in lib.items()}
    everything = _structures(dof)
    matched = 0
    for s, row in zip(everything, _enumerate(dof)):
        if row[2] in name_of:
            assert s.name == name_of[row[2]]
            matched += 1
        else:
            assert s.name == f"S{len(s.types)}{s.types}s{s.name.rsplit('s', 1)[1]}", s.name
    assert matched == len(lib)
    assert len({s.name for s in everything}) == len(everything)


def test_committed_names_are_the_generators():
    for name, text in expected_files("library").items():
        assert (DATA_DIR / name).read_text() == text, f"structures/{name}: regenerate"
