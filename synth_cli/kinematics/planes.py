"""Separating planes: the loop-2 NLP's form of an active self-collision pair
(kinematics/activeset.py), smooth where the segment distance is not.

The closed-form segment distance (kinematics/clearance.py) has kinks where the closest points
switch between the interior and the ends of the segments; an active pair's row sits at its
bound there often (parallel links, a link end against a link), and IPOPT's line search
stalled at them (10-20 backtracks, restoration, the iteration cap from 2-5 of 8 starts of the
costly SCARA structures; docs/performance.md). So an active pair (i, k) gets, at every
keypoint, 4 more variables: a normal n and an offset c, and 5 rows (all >= 0)

    n . a_i - c - r_i' >= 0,   n . b_i - c - r_i' >= 0,
    c - n . a_k - r_k' >= 0,   c - n . b_k - r_k' >= 0,   1 - |n|^2 >= 0,

with r' = r + (safety + NLP margin + PLANE_SLACK_M) / 2. A segment lies on one side of a
plane exactly when both its ends do, and the distance between two convex sets is the largest
gap max_{|n| <= 1} (min_A n.x - max_B n.x) between them, so the rows have a solution exactly
when the segment distance is >= r_i + r_k + safety + margin + slack: the same feasible set
as the pair's clearance row, but bilinear in (n, c) and the endpoints, smooth everywhere.
PLANE_SLACK_M covers IPOPT's constraint tolerance: a result within it of the planes' bounds
satisfies the pair's clearance row (which the active set checks on every result).

The variables start at the closest points of the keypoint's segments (n from the second
segment's closest point to the first's, c in the middle of the gap: every row but the norm
then has the same slack, half the start's distance minus the radii), and they are
internal to the NLP: the results keep x's layout (rho, windows, keypoint blocks).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..bodies.distance import segment_closest

PLANE_SLACK_M = 1e-6
VARIABLES = 4  # n (3), c per pair and keypoint
ROWS = 5


def plane_radii(radii, safety: float, pairs) -> tuple[np.ndarray, np.ndarray]:
    """(r_i', r_k') per pair: each body's radius plus half of the required gap."""
    half = (safety + PLANE_SLACK_M) / 2
    return (np.array([radii[i] + half for i, _ in pairs]),
            np.array([radii[k] + half for _, k in pairs]))


def plane_rows(ends, pairs, radii, safety: float, w) -> ca.SX:
    """The rows (>= 0) of the pairs (body indices (i, k)) of one keypoint; ends: per body
    (a, b) (SX 3 each), w: SX (VARIABLES len(pairs)) = [n, c] per pair."""
    r1, r2 = plane_radii(radii, safety, pairs)
    rows = []
    for j, (i, k) in enumerate(pairs):
        n, c = w[VARIABLES * j:VARIABLES * j + 3], w[VARIABLES * j + 3]
        (a1, b1), (a2, b2) = ends[i], ends[k]
        rows += [ca.dot(n, a1) - c - r1[j], ca.dot(n, b1) - c - r1[j],
                 c - ca.dot(n, a2) - r2[j], c - ca.dot(n, b2) - r2[j], 1 - ca.dot(n, n)]
    return ca.vertcat(*rows)


def plane_start(a: np.ndarray, b: np.ndarray, pairs, radii, safety: float) -> np.ndarray:
    """(..., VARIABLES len(pairs)): n and c of each pair from its closest points; a, b: the
    bodies' endpoints (..., bodies, 3). Where the segments touch (no direction), n is any
    unit vector orthogonal to the first segment."""
    r1, r2 = plane_radii(radii, safety, pairs)
    out = []
    for j, (i, k) in enumerate(pairs):
        c1, c2 = segment_closest(a[..., i, :], b[..., i, :], a[..., k, :], b[..., k, :])
        d = c1 - c2
        norm = np.linalg.norm(d, axis=-1, keepdims=True)
        axis = b[..., i, :] - a[..., i, :]
        other = np.cross(axis, np.where(np.abs(axis[..., :1]) < 0.9 * np.linalg.norm(
            axis, axis=-1, keepdims=True), [1.0, 0, 0], [0, 1.0, 0]))
        other = np.where(np.linalg.norm(other, axis=-1, keepdims=True) > 1e-12, other,
                         [0, 0, 1.0])
        n = np.where(norm > 1e-12, d / np.maximum(norm, 1e-300),
                     other / np.linalg.norm(other, axis=-1, keepdims=True))
        lo1 = np.minimum(np.einsum("...i,...i", n, a[..., i, :]),
                         np.einsum("...i,...i", n, b[..., i, :])) - r1[j]
        hi2 = np.maximum(np.einsum("...i,...i", n, a[..., k, :]),
                         np.einsum("...i,...i", n, b[..., k, :])) + r2[j]
        out.append(np.concatenate([n, ((lo1 + hi2) / 2)[..., None]], axis=-1))
    return np.concatenate(out, axis=-1)
