"""Exact distances between capsules and the environment, batched over samples (numpy).

Every robot body is a capsule: a segment a-b swept by a ball of radius r (a sphere is a
capsule with a == b). Arrays carry a leading batch shape (...), points are (..., 3).

- `segment_segment`: the clamped closest-point algorithm of Ericson (Real-Time Collision
  Detection, 5.1.9); parallel and degenerate segments handled. (The reference toolbox takes
  the closest endpoint pair when both line parameters fall outside [0, 1], which overestimates
  distances: synth does not.)
- boxes and finite cylinders (obstacles): the signed distance function of a convex set is
  convex, so along a segment it has one minimum; golden-section search over the segment
  parameter (`GOLDEN_ITERATIONS` steps: parameter error < 1e-12 of the segment length).
  Negative values are the depth of the deepest point of the segment (the collision test is
  exact in both directions; a penetration depth is not needed). A segment outside a box
  has its distance in closed form instead (`_segment_box_outside`: a convex piecewise
  quadratic in the segment parameter, at most 7 pieces; equal to the search within 1e-12
  m, 5x faster in loop 2's checks), and so has the depth where the segment meets the box
  (`_segment_box_depth`: a convex piecewise linear function, at most 17 breakpoints).
- floor (the half-space z <= z0) and the inside of a box or vertical cylinder: a capsule is
  the convex hull of its two end balls, so its endpoints decide exactly.

Capsule clearances are these segment values minus the radii. Units: metres.
"""

from __future__ import annotations

import numpy as np

GOLDEN_ITERATIONS = 64
_EPS = 1e-12


def _dot(u, v):
    return np.einsum("...i,...i->...", u, v)


def point_segment(p, a, b) -> np.ndarray:
    """Distance from points p to segments a-b."""
    p, a, b = np.asarray(p, float), np.asarray(a, float), np.asarray(b, float)
    ab = b - a
    den = _dot(ab, ab)
    t = np.clip(_dot(p - a, ab) / np.where(den > _EPS, den, 1.0), 0.0, 1.0)
    t = np.where(den > _EPS, t, 0.0)
    return np.linalg.norm(a + t[..., None] * ab - p, axis=-1)


def segment_segment(a1, b1, a2, b2) -> np.ndarray:
    """Distance between segments a1-b1 and a2-b2 (Ericson 5.1.9, clamped)."""
    c1, c2 = segment_closest(a1, b1, a2, b2)
    return np.linalg.norm(c1 - c2, axis=-1)


def segment_closest(a1, b1, a2, b2) -> tuple[np.ndarray, np.ndarray]:
    """The closest points c1 on a1-b1 and c2 on a2-b2 (`segment_segment`)."""
    a1, b1, a2, b2 = (np.asarray(x, float) for x in (a1, b1, a2, b2))
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    a, e, f = _dot(d1, d1), _dot(d2, d2), _dot(d2, r)
    c, b = _dot(d1, r), _dot(d1, d2)
    small1, small2 = a <= _EPS, e <= _EPS
    denom = a * e - b * b
    safe_a, safe_e = np.where(small1, 1.0, a), np.where(small2, 1.0, e)
    # general case; s from the infinite lines (0 where the segments are parallel), clamped
    s = np.where(denom > _EPS * np.maximum(a * e, _EPS),
                 np.clip((b * f - c * e) / np.where(denom > 0, denom, 1.0), 0.0, 1.0), 0.0)
    t = (b * s + f) / safe_e
    # t outside [0, 1]: clamp t and recompute s
    t_c = np.clip(t, 0.0, 1.0)
    s = np.where((t < 0.0) | (t > 1.0), np.clip((t_c * b - c) / safe_a, 0.0, 1.0), s)
    t = t_c
    # degenerate segments (points)
    s = np.where(small1, 0.0, s)
    t = np.where(small1, np.clip(f / safe_e, 0.0, 1.0), t)
    s = np.where(small2 & ~small1, np.clip(-c / safe_a, 0.0, 1.0), s)
    t = np.where(small2, 0.0, t)
    c1 = a1 + s[..., None] * d1
    c2 = a2 + t[..., None] * d2
    return c1, c2


def box_sdf(p, rot, centre, half) -> np.ndarray:
    """Signed distance of points p (..., 3) to the box (rotation rot 3 x 3, centre, half
    sizes): positive outside, minus the distance to the surface inside."""
    local = np.abs((np.asarray(p, float) - centre) @ np.asarray(rot, float)) - half
    outside = np.linalg.norm(np.maximum(local, 0.0), axis=-1)
    return outside + np.minimum(local.max(axis=-1), 0.0)


def cylinder_sdf(p, rot, centre, radius, half_length) -> np.ndarray:
    """Signed distance of points p to a finite cylinder along the local z axis of rot."""
    local = (np.asarray(p, float) - centre) @ np.asarray(rot, float)
    q = np.stack([np.hypot(local[..., 0], local[..., 1]) - radius,
                  np.abs(local[..., 2]) - half_length], axis=-1)
    return np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(axis=-1), 0.0)


def segment_min(sdf, a, b) -> np.ndarray:
    """min over t in [0, 1] of the convex function sdf(a + t (b - a)) (golden section)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ab = b - a
    g = (np.sqrt(5.0) - 1.0) / 2.0
    lo = np.zeros(a.shape[:-1])
    hi = np.ones(a.shape[:-1])
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = sdf(a + x1[..., None] * ab), sdf(a + x2[..., None] * ab)
    for _ in range(GOLDEN_ITERATIONS):
        left = f1 < f2
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        x1n, x2n = hi - g * (hi - lo), lo + g * (hi - lo)
        # reuse one evaluation: the new x2 (left) is the old x1, the new x1 (right) the old x2
        fn = sdf(a + np.where(left, x1n, x2n)[..., None] * ab)
        f1, f2 = np.where(left, fn, f2), np.where(left, f1, fn)
        x1, x2 = np.where(left, x1n, x2), np.where(left, x1, x2n)
    return np.minimum(np.minimum(f1, f2), np.minimum(sdf(a), sdf(b)))


def segment_box(a, b, rot, centre, half) -> np.ndarray:
    """Signed distance of segments a-b to a box: outside in closed form (below), where the
    segment meets the box the depth by `segment_min`."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    half = np.asarray(half, float)
    out = _segment_box_outside(a, b, rot, centre, half)
    hit = out <= 0.0
    if np.any(hit):
        out = np.array(out)
        out[hit] = _segment_box_depth(a[hit], b[hit], rot, centre, half)
    return out


def _segment_box_depth(a, b, rot, centre, half) -> np.ndarray:
    """min over t in [0, 1] of the box's signed distance along segments a-b that meet the
    box, exactly: there it is the minimum of phi(t) = max_i (|u_i + t v_i| - h_i) (inside the
    box the signed distance is phi, outside both are positive), a convex piecewise linear
    function of t, so the minimum is at an end or a breakpoint: where a coordinate crosses
    zero or two of the terms (with either sign) are equal."""
    rot = np.asarray(rot, float)
    u = (a - centre) @ rot
    v = (b - a) @ rot
    cands = [np.zeros(u.shape[:-1]), np.ones(u.shape[:-1])]
    with np.errstate(divide="ignore", invalid="ignore"):
        cands += [-u[..., i] / v[..., i] for i in range(3)]
        for i, j in ((0, 1), (0, 2), (1, 2)):
            for si in (-1.0, 1.0):
                for sj in (-1.0, 1.0):
                    cands.append((half[i] - half[j] - si * u[..., i] + sj * u[..., j])
                                 / (si * v[..., i] - sj * v[..., j]))
    t = np.stack(cands, axis=-1)
    t = np.where(np.isfinite(t), np.clip(t, 0.0, 1.0), 0.0)  # (..., 17)
    p = u[..., None, :] + t[..., None] * v[..., None, :]
    return (np.abs(p) - half).max(axis=-1).min(axis=-1)


def _segment_box_outside(a, b, rot, centre, half) -> np.ndarray:
    """Distance of segments a-b to a box (0 where they meet), exactly: in the box frame,
    p(t) = u + t v and the squared distance sum_i max(|u_i + t v_i| - h_i, 0)^2 is a convex
    piecewise quadratic in t whose pieces end where a coordinate crosses a face plane
    (t = (+-h_i - u_i) / v_i); each piece's minimum is its vertex clipped to the piece."""
    rot = np.asarray(rot, float)
    u = (a - centre) @ rot
    v = (b - a) @ rot
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = np.concatenate([(half - u) / v, (-half - u) / v], axis=-1)
    cross = np.where(np.isfinite(cross), np.clip(cross, 0.0, 1.0), 0.0)
    ts = np.sort(np.concatenate([np.zeros(u.shape[:-1] + (1,)), cross,
                                 np.ones(u.shape[:-1] + (1,))], axis=-1), axis=-1)
    lo, hi = ts[..., :-1], ts[..., 1:]  # (..., 7) pieces
    mid = (lo + hi) / 2
    pm = u[..., None, :] + mid[..., None] * v[..., None, :]  # (..., 7, 3)
    sign = np.sign(pm)
    active = np.abs(pm) > half
    alpha = np.where(active, sign * u[..., None, :] - half, 0.0)
    beta = np.where(active, sign * v[..., None, :], 0.0)
    bb = np.sum(beta * beta, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        vertex = np.where(bb > 0, -np.sum(alpha * beta, axis=-1) / bb, mid)
    t = np.clip(vertex, lo, hi)
    p = u[..., None, :] + t[..., None] * v[..., None, :]
    d2 = np.sum(np.maximum(np.abs(p) - half, 0.0) ** 2, axis=-1)
    return np.sqrt(d2.min(axis=-1))


def segment_cylinder(a, b, rot, centre, radius, half_length) -> np.ndarray:
    return segment_min(lambda p: cylinder_sdf(p, rot, centre, radius, half_length), a, b)


def segment_floor(a, b, z0: float) -> np.ndarray:
    """Height of the lower endpoint above the floor plane z = z0."""
    return np.minimum(np.asarray(a, float)[..., 2], np.asarray(b, float)[..., 2]) - z0


def inside_box(a, b, rot, centre, half) -> np.ndarray:
    """Clearance of a segment to the boundary of a box it should lie in (negative: a part
    is outside): min over the endpoints of -sdf."""
    return np.minimum(-box_sdf(a, rot, centre, half), -box_sdf(b, rot, centre, half))


def inside_vertical_cylinder(a, b, centre_xy, radius, z_lo, z_hi) -> np.ndarray:
    """Clearance of a segment to the boundary of the vertical cylinder it should lie in."""
    centre = np.array([centre_xy[0], centre_xy[1], (z_lo + z_hi) / 2])
    half = (z_hi - z_lo) / 2
    return np.minimum(-cylinder_sdf(a, np.eye(3), centre, radius, half),
                      -cylinder_sdf(b, np.eye(3), centre, radius, half))
