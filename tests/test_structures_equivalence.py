"""No two emitted structures are equivalent or special cases of each other."""

import math
from collections import defaultdict
from dataclasses import replace

import numpy as np
import pytest

from synth_cli.chain import Joint
from synth_cli.dof import TaskDoF
from synth_cli.structures import enumerate_structures, get_structure
from synth_cli.structures.enumerate import signature_of
from synth_cli.structures.equivalence import special_case_residual


@pytest.mark.parametrize("dof", list(TaskDoF))
def test_signatures_pairwise_not_refining(dof):
    groups = defaultdict(list)
    for s in enumerate_structures(dof, include_rank_deficient=True):
        groups[s.types].append(signature_of(s))
    for sigs in groups.values():
        for i, a in enumerate(sigs):
            for j, b in enumerate(sigs):
                assert i == j or not a.refines(b)


def test_numeric_check_finds_rewritings_and_special_cases():
    """Positive controls: the fit finds an equivalent MDH rewriting and a special case."""
    rng = np.random.default_rng(7)
    general = get_structure("S6RRRRRR10")              # R0 R~ R~ R~ R| R|
    j = list(general.joints)
    j[1] = replace(j[1], alpha=math.pi / 2)             # special case alpha2 = pi/2
    special = replace(general, joints=tuple(j), free=tuple(p for p in general.free if p != "alpha2"),
                      bounds=tuple(b for b in general.bounds if b[0] != "alpha2"))
    assert special_case_residual(special, general, rng) < 1e-7
    assert special_case_residual(general, special, rng) > 1e-3
    s = get_structure("S6RRPRRR1")
    j = list(s.joints)
    j[4] = replace(j[4], alpha=-j[4].alpha)             # sign of an axis
    j[2] = replace(j[2], theta=j[2].theta if isinstance(j[2].theta, str) else j[2].theta + math.pi)
    assert special_case_residual(replace(s, joints=tuple(j)), s, rng) < 1e-7


def _pairs(dof, sequences=None):
    groups = defaultdict(list)
    for s in enumerate_structures(dof):
        if sequences is None or s.types in sequences:
            groups[s.types].append(s)
    return [(a, b) for g in groups.values() for a in g for b in g if a is not b]


@pytest.mark.parametrize("dof,seqs", [(TaskDoF.PLANAR, None), (TaskDoF.SCHOENFLIES, None),
                                      (TaskDoF.GENERAL, {"PPRRPR"})])
def test_numeric_no_special_cases(dof, seqs):
    rng = np.random.default_rng(8)
    for a, b in _pairs(dof, seqs):
        assert special_case_residual(a, b, rng, starts=2) > 1e-4, (a.name, b.name)


@pytest.mark.slow
def test_numeric_no_special_cases_general_sample():
    """About 2 s per pair: six sequences with prismatic blocks (the full set takes hours)."""
    rng = np.random.default_rng(9)
    seqs = {"RPRPRP", "PRRPPR", "RRPPRR", "RPPRRR", "RRRPPR", "PRPPRR"}
    for a, b in _pairs(TaskDoF.GENERAL, seqs):
        assert special_case_residual(a, b, rng, starts=4) > 1e-4, (a.name, b.name)
