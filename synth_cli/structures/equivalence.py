"""When are two templates the same robot family, or one a special case of the other?

The motions of a serial chain with free lengths are fixed by the directions of its joint axes
(the lines follow from the free lengths). Between two consecutive revolute joints R_k, R_k+1 the
axes of R_k, of the prismatic joints between them and of R_k+1 are fixed in link k: this *block*
of directions is rigid, whatever q is. Blocks are glued along the shared revolute axes, with the
rotation about that axis free (the joint variable). Block 0 holds the world axes, the prismatic
joints before the first revolute joint and that joint; the last block the last revolute joint and
everything after it.

The *signature* of a template is, per block, the class of |u_i . u_j| for every pair (0
perpendicular, 1 parallel, g general) and, per triple of pairwise non-parallel directions,
whether they are coplanar, at generic free angles (evaluated at two random draws, which must
agree). Signs of axes, pi offsets and the naming of free parameters do not enter.

- Equal signatures: the same family (equivalent MDH writings).
- A is a special case of B only if A *refines* B: every fixed relation of B (0, 1, coplanar)
  holds in A. Fixed relations of B hold for all of B's members (they are analytic in the free
  angles and hold at a generic point), so no refinement means certainly no special case.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from .kinematics import Spec, batch_fk, random_state, sample_angles

TOL = 1e-9
WORLD = {"X": 0, "Y": 1, "Z": 2}


@dataclass(frozen=True)
class Signature:
    types: str
    blocks: tuple[tuple[tuple, str, str], ...]   # (elements, pair classes, triple classes)
    p_rank: int                                   # rank of the prismatic directions

    def refines(self, other: "Signature") -> bool:
        """True if every fixed relation of `other` also holds here (self may be a special case)."""
        if self.types != other.types or len(self.blocks) != len(other.blocks):
            return False
        for (el_a, pa, ta), (el_b, pb, tb) in zip(self.blocks, other.blocks):
            if el_a != el_b:
                return False
            if any(cb != "g" and ca != cb for ca, cb in zip(pa, pb)):
                return False
            if any(cb == "c" and ca != "c" for ca, cb in zip(ta, tb)):
                return False
        return True


def blocks_of(types: str, world: str = "Z") -> list[tuple]:
    """Elements of each rigid block: joint indices and world-axis letters (block 0 only)."""
    rs = [i for i, t in enumerate(types) if t == "R"]
    if not rs:
        return [tuple(world) + tuple(range(len(types)))]
    out = [tuple(world) + tuple(range(rs[0] + 1))]
    for k in range(len(rs) - 1):
        out.append(tuple(range(rs[k], rs[k + 1] + 1)))
    out.append(tuple(range(rs[-1], len(types))))
    return out


def _classes(u: np.ndarray, elements: tuple) -> tuple[np.ndarray, np.ndarray]:
    """Pair classes (S, M, pairs) in {0, 1, 2=g} and triple coplanarity (S, M, triples)."""
    def vec(e):
        if isinstance(e, str):
            v = np.zeros(u.shape[:-2] + (3,))
            v[..., WORLD[e]] = 1.0
            return v
        return u[..., e, :]
    vs = [vec(e) for e in elements]
    pairs = []
    for i, j in combinations(range(len(vs)), 2):
        c = np.abs(np.sum(vs[i] * vs[j], -1))
        pairs.append(np.where(c > 1 - TOL, 1, np.where(c < TOL, 0, 2)))
    triples = []
    for i, j, k in combinations(range(len(vs)), 3):
        det = np.abs(np.sum(np.cross(vs[i], vs[j]) * vs[k], -1))
        triples.append(det < TOL)
    shape = u.shape[:-2]
    return (np.stack(pairs, -1) if pairs else np.zeros(shape + (0,), int),
            np.stack(triples, -1) if triples else np.zeros(shape + (0,), bool))


def signatures(templates: list[tuple[Spec, ...]], rng: np.random.Generator,
               world: str = "Z") -> list[Signature | None]:
    """Signature of each template of one joint sequence (None where the two draws disagree)."""
    types = "".join(s.type for s in templates[0])
    ang = sample_angles(templates, rng, 2)
    a, d, q = random_state(types, ang["beta"].shape[:-1], rng)
    rots, _ = batch_fk(types, ang["beta"], ang["alpha"], ang["theta"], a, d, q)
    u = rots[..., :, :, 2]                        # (2, M, n, 3)
    blocks = blocks_of(types, world)
    per_block = [_classes(u, el) for el in blocks]
    p_idx = [i for i, t in enumerate(types) if t == "P"]
    p_rank = (np.linalg.matrix_rank(np.swapaxes(u[..., p_idx, :], -1, -2), tol=1e-7)
              if p_idx else np.zeros(u.shape[:2], int))
    out: list[Signature | None] = []
    for m in range(len(templates)):
        parts, ok = [], p_rank[0, m] == p_rank[1, m]
        for el, (pc, tc) in zip(blocks, per_block):
            pair = "".join("01g"[c] for c in pc[0, m])
            trip = "".join("c" if c else "-" for c in tc[0, m])
            ok &= pair == "".join("01g"[c] for c in pc[1, m])
            ok &= trip == "".join("c" if c else "-" for c in tc[1, m])
            parts.append((el, pair, trip))
        out.append(Signature(types, tuple(parts), int(p_rank[0, m])) if ok else None)
    return out


def pair_class(sig: Signature, block: int, i, j) -> str:
    """Class ('0', '1', 'g') of elements i, j (joint indices or world letters) in a block."""
    el = sig.blocks[block][0]
    a, b = sorted((el.index(i), el.index(j)))
    k = list(combinations(range(len(el)), 2)).index((a, b))
    return sig.blocks[block][1][k]


# -- numerical check: is A a special case of B? ------------------------------------------------
def structure_axes(structure, rho: dict[str, float], q: np.ndarray):
    """World axis directions (n, 3) and points on the axes (n, 3) of a Structure."""
    from .kinematics import batch_fk
    keys = ("beta", "alpha", "theta", "a", "d")
    vals = {k: np.zeros(len(structure.joints)) for k in keys}
    for i, j in enumerate(structure.joints):
        for k in keys:
            v = getattr(j, k)
            if isinstance(v, str):
                v = 0.0 if v.startswith("q") and v[1:].isdigit() else rho[v]
            vals[k][i] = v
    rots, poss = batch_fk(structure.types, *(vals[k] for k in keys), np.asarray(q, float))
    return rots[:, :, 2], poss


def special_case_residual(a, b, rng: np.random.Generator, starts: int = 6) -> float:
    """Smallest residual of fitting B's parameters and joint values to the axis lines of a
    random member of A (0 when A is a special case of B, up to axis signs and offsets)."""
    from scipy.optimize import least_squares
    rho_a = {p: rng.uniform(lo, hi) * 0.8 for p, lo, hi in a.bounds}
    u_a, p_a = structure_axes(a, rho_a, rng.uniform(-np.pi, np.pi, len(a.joints)))
    is_r = np.array([t == "R" for t in a.types])
    names = list(b.free)
    n = len(b.joints)

    def residual(x):
        u, p = structure_axes(b, dict(zip(names, x[:len(names)])), x[len(names):])
        r_dir = np.cross(u, u_a).ravel()
        r_pos = np.cross(p - p_a, u_a)[is_r].ravel()
        return np.concatenate([r_dir, r_pos])

    best = np.inf
    for _ in range(starts):
        x0 = np.concatenate([[rng.uniform(lo, hi) for _, lo, hi in b.bounds],
                             rng.uniform(-np.pi, np.pi, n)])
        sol = least_squares(residual, x0, xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=400)
        best = min(best, float(np.max(np.abs(sol.fun))))
        if best < 1e-8:
            break
    return best
