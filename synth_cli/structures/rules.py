"""The rules of the structural synthesis (see structures/README.md), as code.

Candidates are MDH templates from a small discrete space (angles 0, pi/2 or free; first-joint
placements along the world axes); a rule is a predicate on the relation signature of a
template (`equivalence.Signature`), so the rules speak about axis relations, not about MDH
writing. What survives the rules still has to pass the task-DoF check.
"""

from __future__ import annotations

import math
import re
from itertools import combinations, product

from ..dof import TaskDoF
from .equivalence import Signature, pair_class
from .kinematics import FREE, Spec

HALF = math.pi / 2
ANGLES = (0.0, HALF, FREE)
SKELETON = re.compile(r"^~*\|=*\|=*$")   # relations between consecutive revolute axes (3T3R)
REL = {"1": "=", "0": "|", "g": "~"}


def sequences(dof: TaskDoF) -> list[str]:
    """Joint sequences: 2T1R any with an R; 3T1R at least one R and one P; 3T3R 3-6 R."""
    n = dof.n_joints
    out = []
    for letters in product("PR", repeat=n):
        seq = "".join(letters)
        n_r = seq.count("R")
        if dof is TaskDoF.PLANAR and n_r >= 1:
            out.append(seq)
        elif dof is TaskDoF.SCHOENFLIES and 1 <= n_r < n:
            out.append(seq)
        elif dof is TaskDoF.GENERAL and n_r >= 3:
            out.append(seq)
    return out


def _first_options(t: str, dof: TaskDoF) -> list[Spec]:
    if dof is TaskDoF.GENERAL:       # first axis along world z, free rotation about it
        return [Spec(t, 0.0, 0.0, FREE if t == "P" else 0.0)]
    if t == "R":
        return [Spec("R", 0.0, 0.0, 0.0)]
    # vertical, or horizontal along x / y (beta, alpha, theta), or horizontal general
    return [Spec("P", 0.0, 0.0, FREE), Spec("P", math.pi, HALF, math.pi),
            Spec("P", HALF, HALF, 0.0), Spec("P", math.pi, HALF, -HALF),
            Spec("P", HALF, HALF, -HALF), Spec("P", FREE, HALF, FREE)]


def candidates(seq: str, dof: TaskDoF) -> list[tuple[Spec, ...]]:
    """All templates of the discrete space for one joint sequence."""
    per_joint = [_first_options(seq[0], dof)]
    for t in seq[1:]:
        thetas = ANGLES if t == "P" else (0.0,)
        per_joint.append([Spec(t, 0.0, al, th) for al in ANGLES for th in thetas])
    return list(product(*per_joint))


# -- predicates on signatures ---------------------------------------------------------------
def _r_index(sig: Signature) -> list[int]:
    return [i for i, t in enumerate(sig.types) if t == "R"]


def relations(sig: Signature) -> str:
    """Relations of consecutive revolute axes: '=' parallel, '|' perpendicular, '~' general."""
    rs = _r_index(sig)
    return "".join(REL[pair_class(sig, k + 1, rs[k], rs[k + 1])] for k in range(len(rs) - 1))


def _joint_pairs(block) -> list[tuple[int, int]]:
    el = [e for e in block[0] if isinstance(e, int)]
    return list(combinations(el, 2))


def _all_fixed(sig: Signature, b: int) -> bool:
    """Every pair of joint axes in block b is parallel or perpendicular."""
    return all(pair_class(sig, b, i, j) in "01" for i, j in _joint_pairs(sig.blocks[b]))


def _prismatic_orthogonal(sig: Signature, b: int) -> bool:
    ps = [e for e in sig.blocks[b][0] if isinstance(e, int) and sig.types[e] == "P"]
    return all(pair_class(sig, b, i, j) == "0" for i, j in combinations(ps, 2))


def _all_general(sig: Signature, b: int) -> bool:
    """Every pair of joint axes general and no three coplanar (a general block)."""
    block = sig.blocks[b]
    joints = [k for k, e in enumerate(block[0]) if isinstance(e, int)]
    if not all(pair_class(sig, b, i, j) == "g" for i, j in _joint_pairs(block)):
        return False
    trip = list(combinations(range(len(block[0])), 3))
    return all(block[2][k] == "-" for k, t in enumerate(trip) if set(t) <= set(joints))


def _cartesian_tail(sig: Signature) -> bool:
    """The last block is R followed by three prismatic joints."""
    return sig.types.endswith("RPPP")


def _cartesian_ok(sig: Signature) -> bool:
    """Three mutually perpendicular prismatic joints in general orientation to the last R."""
    b = len(sig.blocks) - 1
    r = _r_index(sig)[-1]
    ps = [r + 1, r + 2, r + 3]
    return (_prismatic_orthogonal(sig, b)
            and all(pair_class(sig, b, r, p) == "g" for p in ps))


def general_ok(sig: Signature) -> bool:
    """3T3R rules; see structures/README.md."""
    if sig.p_rank != sig.types.count("P"):
        return False
    rel = relations(sig)
    if not SKELETON.match(rel):
        return False
    if not _all_general(sig, 0):
        return False
    last = len(sig.blocks) - 1
    for b in range(1, last + 1):
        if b < last and rel[b - 1] == "~":
            if not _all_general(sig, b):
                return False
        elif b == last and _cartesian_tail(sig):
            if not _cartesian_ok(sig):
                return False
        elif not _fixed_block_ok(sig, b, family_axis(sig, b)):
            return False
    return True


def family_axis(sig: Signature, b: int) -> int | None:
    """Revolute axis about which a perpendicular block may hold a family (README: families):
    the first '|' block about its first axis when no '~' precedes it, the second '|' block
    about its last axis; None elsewhere."""
    rel = relations(sig)
    if b == 0 or b > len(rel) or rel[b - 1] != "|":
        return None
    rs = _r_index(sig)
    nth = rel[:b].count("|")
    if nth == 1 and "~" not in rel:
        return rs[b - 1]
    return rs[b] if nth == 2 else None


def _prismatic(sig: Signature, b: int) -> list[int]:
    return [e for e in sig.blocks[b][0] if isinstance(e, int) and sig.types[e] == "P"]


def _fixed_block_ok(sig: Signature, b: int, axis: int | None) -> bool:
    """A block of the fixed region: only parallel/perpendicular pairs and mutually
    perpendicular P joints, or (where `axis` allows) a family about `axis`; a fixed block that
    is a special case of the allowed family is rejected."""
    ps = _prismatic(sig, b)
    if _all_fixed(sig, b) and _prismatic_orthogonal(sig, b):
        if axis is None:
            return True
        j = [k for k, p in enumerate(ps) if pair_class(sig, b, axis, p) == "1"]
        first = axis == sig.blocks[b][0][0]
        return not j or (j[0] == 0 if first else j[0] == len(ps) - 1)
    return axis is not None and _family_ok(sig, b, axis, ps)


def _family_ok(sig: Signature, b: int, axis: int, ps: list[int]) -> bool:
    """P_j parallel to `axis`; the P joints on the side of P_j away from `axis` (before it for
    the block's first axis, after it for the last) are general about `axis` (perpendicular to
    it, general to the block's other R axis), the others fixed; mutually perpendicular within
    each side, general across."""
    el = sig.blocks[b][0]
    first = axis == el[0]
    other = el[-1] if first else el[0]
    par = [k for k, p in enumerate(ps) if pair_class(sig, b, axis, p) == "1"]
    if len(par) != 1:
        return False
    j = par[0]
    free, fixed = (ps[:j], ps[j + 1:]) if first else (ps[j + 1:], ps[:j])
    if not free:
        return False
    pc = lambda u, v: pair_class(sig, b, u, v)   # noqa: E731
    return (all(pc(axis, p) == "0" for p in free + fixed)
            and all(pc(other, p) == "g" for p in free)
            and all(pc(other, p) in "01" for p in fixed)
            and all(pc(u, v) == "0" for side in (free, fixed) for u, v in combinations(side, 2))
            and all(pc(u, v) == "g" for u in free for v in fixed)
            and all(pc(ps[j], p) == "0" for p in free + fixed))


def _horizontal(sig: Signature, b: int, i: int) -> bool:
    """Axis of joint i is perpendicular to world z (R axes are all vertical in 2T1R/3T1R)."""
    if b == 0:
        return pair_class(sig, 0, "Z", i) == "0"
    r = sig.blocks[b][0][0]
    return pair_class(sig, b, r, i) == "0"


def _vertical(sig: Signature, b: int, i: int) -> bool:
    return pair_class(sig, b, "Z" if b == 0 else sig.blocks[b][0][0], i) == "1"


def _first_block_ok(sig: Signature) -> bool:
    """Before the first R: a horizontal first joint lies along world x or y (base twins); a
    horizontal prismatic joint directly after a vertical one has a general horizontal direction
    (general to x, y and the earlier horizontal ones); one directly after a horizontal one is
    perpendicular to it."""
    joints = [e for e in sig.blocks[0][0] if isinstance(e, int) and sig.types[e] == "P"]
    seen: list[int] = []
    for i in joints:
        if not _horizontal(sig, 0, i):
            continue
        if i == 0:
            ok = any(pair_class(sig, 0, w, i) == "1" for w in "XY")
        elif not _horizontal(sig, 0, i - 1):
            ok = all(pair_class(sig, 0, w, i) == "g" for w in ["X", "Y", *seen])
        else:
            ok = pair_class(sig, 0, i - 1, i) == "0"
        if not ok:
            return False
        seen.append(i)
    return True


def planar_ok(sig: Signature) -> bool:
    """2T1R/3T1R rules: vertical R, horizontal P except (3T1R) exactly one vertical P."""
    n_p = sig.types.count("P")
    if sig.p_rank != n_p:
        return False
    if sig.types.endswith("RPPP"):
        return _cartesian_ok(sig)
    vertical = 0
    for b, block in enumerate(sig.blocks):
        for i in (e for e in block[0] if isinstance(e, int) and sig.types[e] == "P"):
            if _horizontal(sig, b, i):
                continue
            if not _vertical(sig, b, i):
                return False
            vertical += 1
        if b > 0 and not (_prismatic_orthogonal(sig, b) and _all_fixed(sig, b)):
            return False
    want = 1 if len(sig.types) == 4 else 0
    return vertical == want and _first_block_ok(sig)


def rules_ok(sig: Signature, dof: TaskDoF) -> bool:
    return general_ok(sig) if dof is TaskDoF.GENERAL else planar_ok(sig)


def describe(sig: Signature) -> str:
    """The rule outcome in words: relations of the revolute axes and where each P sits."""
    rs = _r_index(sig)
    rel = relations(sig)
    last = len(sig.blocks) - 1
    parts = [f"R-relations {rel or '-'}"]
    for b, block in enumerate(sig.blocks):
        ps = [e for e in block[0] if isinstance(e, int) and sig.types[e] == "P"]
        if not ps:
            continue
        general = b == 0 or rel[b - 1:b] == "~"
        if b == last and _cartesian_tail(sig):
            parts.append("P{}-P{} Cartesian block".format(ps[0] + 1, ps[-1] + 1))
            continue
        ends = [r for r in (rs[b - 1] if b > 0 else None, rs[b] if b < len(rs) else None)
                if r is not None]
        for p in ps:
            if general and b < last and _all_general(sig, b):
                parts.append(f"P{p + 1} general")
                continue
            par = [f"R{r + 1}" for r in ends if pair_class(sig, b, r, p) == "1"]
            per = [f"R{r + 1}" for r in ends if pair_class(sig, b, r, p) == "0"]
            gen = [f"R{r + 1}" for r in ends if pair_class(sig, b, r, p) == "g"]
            text = f"P{p + 1}"
            text += f" par {','.join(par)}" if par else ""
            text += f" perp {','.join(per)}" if per else ""
            text += f" general to {','.join(gen)}" if gen else ""
            parts.append(text)
        axis = family_axis(sig, b)
        if axis is not None and not _all_fixed(sig, b):
            parts.append(f"family about R{axis + 1}")
    return "; ".join(parts)
