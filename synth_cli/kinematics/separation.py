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
A body against a box obstacle likewise: the box's 8 corners take the place of the second
segment's ends (radius 0, the body's side the whole gap: 11 rows), exact where the ball
cover of kinematics/clearance.py is conservative and its box distance has kinks.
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


def box_corners(ob) -> np.ndarray:
    """(8, 3) world corners of a box obstacle."""
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return ob.centre + (signs * np.asarray(ob.size_m) / 2) @ np.asarray(ob.rotation).T


def _radii(unit, radii, safety: float) -> tuple[float, float]:
    """(r_i', r_k') of a unit: each body's radius plus half of the required gap; a box has
    radius 0 and the body the whole gap."""
    gap = safety + PLANE_SLACK_M
    if unit[0] == "box":
        return radii[unit[1]] + gap, 0.0
    return radii[unit[1]] + gap / 2, radii[unit[2]] + gap / 2


def plane_radii(units, radii, safety: float) -> np.ndarray:
    """The radii r' the rows of `units` subtract (`plane_rows`' r): per pair of bodies r_i'
    and r_k', per body and box r_i' (the box's is 0, a constant of the rows). safety: the
    clearance the NLP requires (`clearance.nlp_clearance_m`)."""
    out: list[float] = []
    for unit in units:
        r1, r2 = _radii(unit, radii, safety)
        out += [r1] if unit[0] == "box" else [r1, r2]
    return np.array(out, dtype=float)


def plane_rows(ends, units, radii, safety: float, w, r=None) -> ca.SX:
    """The rows (>= 0) of the units of one keypoint: ("self", i, k) a pair of bodies,
    ("box", i, obstacle) a body and a box obstacle; ends: per body (a, b) (SX 3 each), w: SX
    (VARIABLES len(units)) = [n, c] per unit. r: None, or an SX vector laid out as
    `plane_radii` that takes the place of the numbers from radii and safety (the same
    operations: with r = plane_radii(...) the same values bit for bit), so that the rows'
    functions do not depend on the bodies' sizes nor the safety distance."""
    rows, at = [], 0
    for j, unit in enumerate(units):
        n, c = w[VARIABLES * j:VARIABLES * j + 3], w[VARIABLES * j + 3]
        r1, r2 = _radii(unit, radii, safety)
        if r is not None:
            r1, r2 = r[at], (r2 if unit[0] == "box" else r[at + 1])
            at += 1 if unit[0] == "box" else 2
        a1, b1 = ends[unit[1]]
        rows += [ca.dot(n, a1) - c - r1, ca.dot(n, b1) - c - r1]
        other = ends[unit[2]] if unit[0] == "self" else [ca.DM(p) for p in
                                                         box_corners(unit[2])]
        rows += [c - ca.dot(n, p) - r2 for p in other] + [1 - ca.dot(n, n)]
    return ca.vertcat(*rows)


def unit_rows(unit) -> int:
    return 5 if unit[0] == "self" else 11


def _box_closest(a, b, ob) -> tuple[np.ndarray, np.ndarray]:
    """Approximate closest points (segment, box) of segments a-b (..., 3): the nearest of 65
    points along the segment to its nearest point of the box."""
    t = np.linspace(0.0, 1.0, 65)[:, None]
    pts = a[..., None, :] + t * (b - a)[..., None, :]  # (..., 65, 3)
    rot, half = np.asarray(ob.rotation), np.asarray(ob.size_m) / 2
    local = (pts - ob.centre) @ rot
    near = np.clip(local, -half, half) @ rot.T + ob.centre
    dist = np.linalg.norm(pts - near, axis=-1)
    k = np.argmin(dist, axis=-1)[..., None, None]
    return (np.take_along_axis(pts, k, axis=-2)[..., 0, :],
            np.take_along_axis(near, k, axis=-2)[..., 0, :])


def plane_start(a: np.ndarray, b: np.ndarray, units, radii, safety: float) -> np.ndarray:
    """(..., VARIABLES len(units)): n and c of each unit from its closest points; a, b: the
    bodies' endpoints (..., bodies, 3). Where the two touch (no direction), n is any unit
    vector orthogonal to the body's segment."""
    out = []
    for unit in units:
        r1, r2 = _radii(unit, radii, safety)
        i = unit[1]
        if unit[0] == "self":
            k = unit[2]
            c1, c2 = segment_closest(a[..., i, :], b[..., i, :], a[..., k, :], b[..., k, :])
            others = [a[..., k, :], b[..., k, :]]
        else:
            c1, c2 = _box_closest(a[..., i, :], b[..., i, :], unit[2])
            others = [np.broadcast_to(p, c1.shape) for p in box_corners(unit[2])]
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
                         np.einsum("...i,...i", n, b[..., i, :])) - r1
        hi2 = np.max([np.einsum("...i,...i", n, p) for p in others], axis=0) + r2
        out.append(np.concatenate([n, ((lo1 + hi2) / 2)[..., None]], axis=-1))
    return np.concatenate(out, axis=-1)
