"""Sparse assembly of the loop-2 NLP's derivatives (kinematics/nlp.py `Loop2Problem._build`):
per-keypoint functions mapped over the M keypoints, their nonzeros scattered into the NLP's
sparse Jacobian and Hessian by the rows and columns they have in g and x.

`mapped_block` and `mapped_hessian` do so for a set of keypoint functions "g", "jac", "hess"
(the clearance rows and separating planes, kinematics/rowfns.py); `triplet`, `nonzeros` and
`scatter` are the pieces the NLP's own keypoint functions use as well. `determinant`: the
conditioning measure's determinant with fewer instructions and a smaller Hessian than
`casadi.det`.
"""

from __future__ import annotations

import itertools

import casadi as ca
import numpy as np


def triplet(sp: ca.Sparsity) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of the nonzeros of `sp`, in its order."""
    rows, cols = sp.get_triplet()
    return np.array(rows, dtype=np.int64), np.array(cols, dtype=np.int64)


def nonzeros(matrix) -> ca.MX:
    """The structural nonzeros of an MX matrix as a dense column (column-major order)."""
    return ca.sparsity_cast(matrix, ca.Sparsity.dense(matrix.nnz(), 1))


def scatter(values, rows: np.ndarray, cols: np.ndarray, nrow: int, ncol: int) -> ca.MX:
    """The sparse nrow x ncol MX matrix with values[t] at (rows[t], cols[t]); values at the
    same place are summed."""
    key = cols.astype(np.int64) * nrow + rows
    uniq, inv = np.unique(key, return_inverse=True)
    sp = ca.Sparsity.triplet(nrow, ncol, (uniq % nrow).tolist(), (uniq // nrow).tolist())
    if len(uniq) == len(key):
        order = np.empty(len(key), dtype=np.int64)
        order[inv] = np.arange(len(key))
        nz = values[order.tolist()]
    else:
        gather = ca.DM(ca.Sparsity.triplet(len(uniq), len(key), inv.tolist(),
                                           list(range(len(key)))), 1.0)
        nz = ca.mtimes(gather, values)
    return ca.sparsity_cast(nz, sp)


def mapped_block(loc, args, m: int, row0: int, columns, shared=None):
    """(g (M nc) from "g", Jacobian values, rows, cols, g (M nc) from "jac") of keypoint
    functions `loc` (a clearance or plane set: "g", "jac", "hess") mapped over the m
    keypoints with `args` (the first shared, the others one column per keypoint), their
    rows starting at row0 of g; columns(k): keypoint k's indices in x of the functions'
    inputs after the first; `shared`: per argument whether it is the same for every
    keypoint (default: the first only). The NLP's g takes the first (IPOPT evaluates g at
    every line-search trial: without the Jacobian), its jac_g the last (one call for
    both); the same values (the same SX expressions)."""
    shared = shared or [True] + [False] * (len(args) - 1)
    g_only = loc["g"].map(m, shared, [False])(*args)
    g_k, jac_k = loc["jac"].map(m, shared, [False, False])(*args)
    jr, jc = triplet(loc["jac"].sparsity_out(1))
    nc = loc["g"].numel_out(0)
    rows = np.concatenate([row0 + k * nc + jr for k in range(m)])
    cols = np.concatenate([columns(k)[jc] for k in range(m)])
    return ca.vec(g_only), nonzeros(jac_k), rows, cols, ca.vec(g_k)


def mapped_hessian(loc, args, m: int, lam, columns, shared=None):
    """(values, rows, cols) of the Hessian triangle of `mapped_block`'s rows; lam (M nc)."""
    shared = (shared or [True] + [False] * (len(args) - 1)) + [False]
    hess_k = loc["hess"].map(m, shared, [False])(
        *args, ca.reshape(lam, loc["g"].numel_out(0), m))
    hr, hc = triplet(loc["hess"].sparsity_out(0))
    return (nonzeros(hess_k), np.concatenate([columns(k)[hr] for k in range(m)]),
            np.concatenate([columns(k)[hc] for k in range(m)]))


def determinant(a):
    """det(a) of a square SX/MX matrix by Laplace expansion along the rows with each minor of
    the lower rows computed once (n 2^(n-1) products: 352 SX instructions for 6 x 6 against
    1992 for `casadi.det`, and a Hessian 2.8x smaller)."""
    n = a.shape[0]
    minors = {(j,): a[n - 1, j] for j in range(n)}
    for r in range(n - 2, -1, -1):
        new = {}
        for cols in itertools.combinations(range(n), n - r):
            acc = 0
            for i, j in enumerate(cols):
                term = a[r, j] * minors[cols[:i] + cols[i + 1:]]
                acc = acc + term if i % 2 == 0 else acc - term
            new[cols] = acc
        minors = new
    return minors[tuple(range(n))]
