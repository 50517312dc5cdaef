"""No two emitted structures are equivalent or special cases of each other."""

import math
from collections import defaultdict
from dataclasses import replace

import numpy as np
import pytest

from synth_cli.dof import TaskDoF
from synth_cli.structures import enumerate_structures, get_structure
from synth_cli.structures.enumerate import signature_of
from synth_cli.structures.equivalence import signatures, special_case_residual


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
    seqs = {"RPRPRP", "PRRPPR", "RRPPRR", "RPPRRR", "RRRPPR", "PRPPRR", "RPPPRR", "RRPPPR"}
    for a, b in _pairs(TaskDoF.GENERAL, seqs):
        assert special_case_residual(a, b, rng, starts=4) > 1e-4, (a.name, b.name)


def _fixed_special_cases(template):
    """Templates with one free theta of a prismatic joint fixed to 0 or pi/2."""
    for i, spec in enumerate(template):
        if spec.type == "P" and spec.theta is None:
            for value in (0.0, math.pi / 2):
                yield template[:i] + (replace(spec, theta=value),) + template[i + 1:]


@pytest.mark.parametrize("dof", list(TaskDoF))
def test_special_cases_of_families_not_emitted(dof):
    """Fixing a free angle of an emitted structure either changes nothing (an absorbed angle:
    the same signature) or gives a special case, which must not be emitted in its own right."""
    from synth_cli.structures.enumerate import _enumerate, _world
    rng = np.random.default_rng(11)
    rows = _enumerate(dof)
    emitted = {r[2] for r in rows}
    families = 0
    for seq in sorted({r[0] for r in rows}):
        group = [r for r in rows if r[0] == seq]
        cases = [(r[2], c) for r in group for c in _fixed_special_cases(r[1])]
        if not cases:
            continue
        for (sig, _), special in zip(cases, signatures([c for _, c in cases], rng, _world(dof))):
            if special is not None and special != sig:
                assert special.refines(sig) and special not in emitted
                families += 1
    assert families == {TaskDoF.PLANAR: 0, TaskDoF.SCHOENFLIES: 12, TaskDoF.GENERAL: 74}[dof]


def test_family_special_case_numerically():
    """Positive control: S6RRPPRR8 (P4 general about R5) contains its fixed cases."""
    rng = np.random.default_rng(12)
    family = get_structure("S6RRPPRR8")
    assert isinstance(family.joints[2].theta, str)
    for value in (0.0, math.pi / 2):
        j = list(family.joints)
        j[2] = replace(j[2], theta=value)
        free = tuple(p for p in family.free if p != family.joints[2].theta)
        special = replace(family, joints=tuple(j), free=free,
                          bounds=tuple(b for b in family.bounds if b[0] in free))
        assert special_case_residual(special, family, rng) < 1e-7
        assert special_case_residual(family, special, rng) > 1e-3
