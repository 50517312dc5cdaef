"""Loop 1: enumerate every serial structure for a task from the rules.

Per joint sequence: all templates of the discrete candidate space (`rules.candidates`), their
relation signatures, the rules, the task-DoF check, then one representative per signature (the
simplest MDH writing: fewest free angles, then the first in candidate order). Equal signatures
are equivalent writings; the rules put general angles only in general blocks and in the
families of perpendicular blocks, whose fixed special cases they reject, so no emitted
structure refines (is a special case of) another; `tests/test_structures_equivalence.py` checks
both, the latter also numerically. Names come from the committed lists (naming.py).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..chain import Joint, JointType
from ..dof import TaskDoF
from ..errors import ConfigError
from .dofcheck import DofStatus, check_templates
from .equivalence import Signature, signatures
from .kinematics import FREE, Spec
from .naming import NAME, assign_names, committed_source, order_key
from .record import Structure
from .rules import candidates, rules_ok, sequences

SEED = 20181123          # fixed: the enumeration is a deterministic function of the rules
LENGTH_BOUNDS_M = (-1.0, 1.0)
ANGLE_BOUNDS_RAD = (-math.pi, math.pi)


def _world(dof: TaskDoF) -> str:
    return "Z" if dof is TaskDoF.GENERAL else "XYZ"


def _preference(template: tuple[Spec, ...], index: int) -> tuple:
    """Which of several equivalent writings to emit: the library's style, i.e. a free theta on
    every prismatic joint but the last where that changes no axis relation, otherwise as few
    free angles as possible, then the first in candidate order."""
    last = len(template) - 1
    free_theta = sum(s.type == "P" and s.theta is FREE for i, s in enumerate(template)
                     if i < last)
    n_free = sum(getattr(s, k) is FREE for s in template for k in ("beta", "alpha", "theta"))
    return (-free_theta, n_free, index)


def candidates_of(seq: str, dof: TaskDoF, rng: np.random.Generator):
    """(template, signature, status) of every candidate of a sequence that passes the rules,
    one per signature."""
    cands = candidates(seq, dof)
    sigs = signatures(cands, rng, _world(dof))
    best: dict[Signature, tuple] = {}
    for k, (t, s) in enumerate(zip(cands, sigs)):
        if s is None or not rules_ok(s, dof):
            continue
        key = _preference(t, k)
        if s not in best or key < best[s][0]:
            best[s] = (key, t)
    chosen = sorted(best.items(), key=lambda item: order_key(item[1][1]))
    templates = [t for _, (_, t) in chosen]
    status = check_templates(templates, dof, rng) if templates else []
    return [(t, s, st) for (s, _), t, st in zip(chosen, templates, status)]


def template_joints(template: tuple[Spec, ...]) -> tuple[Joint, ...]:
    """MDH joints: free angles named beta<i>/alpha<i>/theta<i>, lengths a<i> (i>=2), d<i> (R)."""
    joints = []
    for i, s in enumerate(template, start=1):
        e = {"beta": s.beta, "alpha": s.alpha, "theta": s.theta}
        e = {k: (f"{k}{i}" if v is FREE else float(v)) for k, v in e.items()}
        is_r = s.type == "R"
        joints.append(Joint(JointType(s.type), beta=e["beta"], b=0.0, alpha=e["alpha"],
                            a=f"a{i}" if i > 1 else 0.0,
                            theta=f"q{i}" if is_r else e["theta"],
                            d=f"d{i}" if is_r else f"q{i}", offset=0.0))
    return tuple(joints)


def make_structure(name: str, dof: TaskDoF, template: tuple[Spec, ...],
                   status: DofStatus = DofStatus.OK) -> Structure:
    joints = template_joints(template)
    chain_params = Structure(name, dof, joints, (), (), dof.mask).chain().params
    bounds = tuple((p, *(ANGLE_BOUNDS_RAD if p.startswith(("alpha", "theta", "beta"))
                         else LENGTH_BOUNDS_M)) for p in chain_params)
    return Structure(name, dof, joints, chain_params, bounds, dof.mask,
                     rank_deficient=status is DofStatus.RANK_DEFICIENT)


@lru_cache(maxsize=None)
def _enumerate(dof: TaskDoF) -> tuple[tuple[str, tuple, Signature, DofStatus], ...]:
    rng = np.random.default_rng(SEED)
    rows = []
    for seq in sequences(dof):
        for t, s, st in candidates_of(seq, dof, rng):
            if st is not DofStatus.FAILED:
                rows.append((seq, t, s, st))
    return tuple(rows)


def _merged(rows, dof: TaskDoF) -> list:
    """Drop base-orientation twins: keep the first of each signature taken without x/y."""
    if dof is TaskDoF.GENERAL:
        return list(rows)
    rng = np.random.default_rng(SEED + 1)
    seen, out = set(), []
    for row in rows:
        key = signatures([row[1]], rng, "Z")[0]
        if key not in seen:
            seen.add(key)
            out.append(row)
    return out


def structures_named(dof: TaskDoF, source) -> tuple[Structure, ...]:
    """Every enumerated structure (rank-deficient included), named from `source`
    (signature -> name; see naming.py)."""
    rows = _enumerate(dof)
    names = assign_names(rows, source)
    return tuple(make_structure(n, dof, r[1], r[3]) for n, r in zip(names, rows))


@lru_cache(maxsize=None)
def _structures(dof: TaskDoF) -> tuple[Structure, ...]:
    """Named from the committed lists in structures/ (written by the generator)."""
    return structures_named(dof, committed_source(dof))


def enumerate_structures(dof: TaskDoF, merge_base_twins: bool = False,
                         include_rank_deficient: bool = False) -> tuple[Structure, ...]:
    """Every structure for the task, in sequence order (the same order as the generated lists)."""
    dof = dof if isinstance(dof, TaskDoF) else TaskDoF.parse(dof)
    return select(_structures(dof), dof, merge_base_twins, include_rank_deficient)


def select(everything: tuple[Structure, ...], dof: TaskDoF, merge_base_twins: bool = False,
           include_rank_deficient: bool = False) -> tuple[Structure, ...]:
    """The subset of `structures_named(dof, ...)` that `enumerate_structures` returns."""
    rows = _enumerate(dof)
    keep = list(zip(everything, rows))
    if merge_base_twins:
        kept = {id(r) for r in _merged(rows, dof)}
        keep = [(s, r) for s, r in keep if id(r) in kept]
    return tuple(s for s, _ in keep if include_rank_deficient or not s.rank_deficient)


def signature_of(structure: Structure) -> Signature:
    """The relation signature of an emitted structure (for equivalence checks)."""
    for s, r in zip(_structures(structure.dof), _enumerate(structure.dof)):
        if s.name == structure.name:
            return r[2]
    raise ConfigError(f"structure {structure.name}: not an enumerated structure")


def get_structure(name: str) -> Structure:
    """The enumerated structure of that name (any task); ConfigError for an unknown name."""
    text = str(name).strip()
    by_joints = {dof.n_joints: dof for dof in TaskDoF}
    # a text that is no structure name (naming.NAME) is rejected without enumerating
    # structures (all three task DoFs took 11-16 s)
    m = NAME.match(text)
    n = int(m.group(1)) if m and int(m.group(1)) == len(m.group(2)) else None
    if n in by_joints:
        for s in _structures(by_joints[n]):
            if s.name == text:
                return s
    raise ConfigError(f"structure {text!r}: unknown name; see `synth structures 2T1R|3T1R|3T3R`")
