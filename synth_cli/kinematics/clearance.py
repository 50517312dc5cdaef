"""The loop-2 NLP's clearance constraints at one keypoint (CasADi SX), from the bodies of
`synth_cli.bodies` (which owns the exact distances used by the screening and the check).

Every constraint is g >= 0 and smooth almost everywhere (IPOPT needs gradients that do not
vanish or jump much near the feasible boundary):
- self-collision pairs: the clamped closed-form segment-segment distance (Ericson 5.1.9 with
  fmin/fmax and if_else; a small Tikhonov term SEGMENT_REG_M2 in the denominators keeps
  short and parallel segments well-conditioned),
  squared and divided by c^2: |d|^2 / c^2 - 1 with c = r1 + r2 + safety. Squared because
  sqrt is not differentiable at 0; kinks only where the clamping case changes (measure zero).
- sphere obstacles: the clamped point-segment distance, squared, the same way.
- box and cylinder obstacles: there is no closed-form segment-box distance. The capsule is
  covered by COVER_POINTS balls centred on its axis (spacing L / (COVER_POINTS - 1), radius
  sqrt(r^2 + (spacing / 2)^2), which contain the capsule); each ball's signed distance to
  the obstacle (its SDF with a smoothed norm outside) must be >= its radius + safety.
  Conservative by at most the radius increase; the full-trajectory check is exact.
- floor and the installation space: a capsule lies in a convex set exactly when both end
  balls do: linear (floor, box) or quadratic (cylinder wall) in the endpoints, exact.
These rows decide which pairs are active (kinematics/activeset.py) and form the full NLP;
in the NLP of an active set a pair of bodies or a body and a box is a separating plane
instead (kinematics/separation.py: exact and without kinks).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..bodies import RobotBodies
from ..bodies.shapes import Environment, ShapeKind, SpaceKind

COVER_POINTS = 5
# The NLP asks for this much more than the safety distance at the keypoints, so that the
# clearance between keypoints (checked exactly on every sample afterwards) rarely falls
# below the safety distance (without it, 1 of 3 example optima dipped 0.2-10 mm below).
NLP_MARGIN_M = 0.01
# A clearance row enters the NLP of a start once its distance comes within this much of its
# bound (kinematics/activeset.py). Measured on scara_cell S4RRPR1: 30 mm put 36 of its 63
# rows per keypoint into the NLP (0.5-2.2 s per start), 5 mm 2 rows (0.3-0.9 s), the same
# optimum.
ACTIVATION_BAND_M = 0.005
_EPS = 1e-9
# Tikhonov term of the closest-point problems: min |w(s, t)|^2 + REG (s^2 + t^2) over the
# unit box (what Ericson's formulas compute with REG added to |d1|^2 and |d2|^2). With 1e-9
# (a guard only) a link that the size objective shrinks to zero length (|d|^2 ~ 1e-8) or two
# parallel links (SCARA: all vertical) made the Hessian ~1/|d|^2 and IPOPT ran into its
# iteration cap; with 1e-5 the closest points stay well-conditioned. The value is the
# distance between two points of the segments, so it never underestimates the distance and
# overestimates it by little: |w|^2 <= d^2 + 2 REG (at d = 60 mm: 0.17 mm; the NLP margin
# is 10 mm, and the full-trajectory check is exact).
SEGMENT_REG_M2 = 1e-5


def nlp_clearance_m(env: Environment) -> float:
    """The clearance loop 2's NLP requires of every checked pair at the keypoints: the
    safety distance plus NLP_MARGIN_M (its clearance rows here, its separating planes
    kinematics/separation.py, the infeasible reason's note kinematics/iterates.py)."""
    return env.safety_distance_m + NLP_MARGIN_M


def _clamp(x):
    return ca.fmin(ca.fmax(x, 0), 1)


def segment_segment_sq(a1, b1, a2, b2):
    """Squared distance between segments (SX), Ericson's clamped closest points."""
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    a, e = ca.dot(d1, d1) + SEGMENT_REG_M2, ca.dot(d2, d2) + SEGMENT_REG_M2
    b, c, f = ca.dot(d1, d2), ca.dot(d1, r), ca.dot(d2, r)
    denom = a * e - b * b  # > 0 (Cauchy-Schwarz plus eps)
    s = _clamp((b * f - c * e) / denom)
    t = (b * s + f) / e
    tc = _clamp(t)
    s = ca.if_else(ca.logic_or(t < 0, t > 1), _clamp((tc * b - c) / a), s)
    w = a1 + s * d1 - a2 - tc * d2
    return ca.dot(w, w)


def point_segment_sq(p, a, b):
    ab = b - a
    t = _clamp(ca.dot(p - a, ab) / (ca.dot(ab, ab) + SEGMENT_REG_M2))
    w = a + t * ab - p
    return ca.dot(w, w)


def _sdf(ob, p):
    """Signed distance of point p (SX 3) to a box or cylinder obstacle, smoothed outside."""
    rot, c = ca.DM(ob.rotation), ca.DM(ob.centre)
    local = rot.T @ (p - c)
    if ob.kind is ShapeKind.BOX:
        q = ca.fabs(local) - ca.DM(np.asarray(ob.size_m) / 2)
    else:
        q = ca.vertcat(ca.sqrt(local[0] ** 2 + local[1] ** 2 + _EPS**2) - ob.size_m[0],
                       ca.fabs(local[2]) - ob.size_m[1] / 2)
    outside = ca.sqrt(ca.sumsqr(ca.fmax(q, 0)) + 1e-12)
    return outside + ca.fmin(ca.mmax(q), 0)


def capsule_ends(bodies: RobotBodies, frames, t_ee) -> list[tuple]:
    """Per body its world endpoints (a, b) (SX 3 each) from the `ChainModel.fk` output."""
    allf = [frames[:, 4 * k:4 * k + 4] for k in range(frames.shape[1] // 4)] + [t_ee]

    def point(fi, pt):
        f = allf[fi]
        return f[:3, :3] @ ca.DM(pt) + f[:3, 3]

    return [(point(b.frame_a, b.point_a), point(b.frame_b, b.point_b)) for b in bodies.bodies]


def self_rows(bodies: RobotBodies, env: Environment) -> list[tuple[int, int]]:
    """The self-collision pairs (i, k) with a row, in row order: the first rows of
    `clearance_rows`."""
    r, safety = bodies.radii, nlp_clearance_m(env)
    return [(i, k) for i, k in bodies.self_pairs if r[i] + r[k] + safety > 0]


def keypoint_clearance(bodies: RobotBodies, env: Environment, frames, t_ee) -> ca.SX:
    """All clearance constraints (g >= 0) of one configuration; frames: SX 4 x 4(n+1) (the
    `ChainModel.fk` output), t_ee: SX 4 x 4."""
    return clearance_rows(bodies, env, frames, t_ee, 0.0)[0]


def clearance_rows(bodies: RobotBodies, env: Environment, frames, t_ee, band_m: float,
                   labels: list | None = None) -> tuple[ca.SX, np.ndarray]:
    """(g, thresholds): `keypoint_clearance`'s rows and, per row, the value g takes where the
    row's distance exceeds what the row requires by band_m (every row is increasing in its
    distance, so g < threshold exactly when that distance is within band_m of its bound).
    `labels` (a list) receives per row the pair label of `RobotBodies.clearances`."""
    labels = [] if labels is None else labels
    names = [b.name for b in bodies.bodies]
    ends = capsule_ends(bodies, frames, t_ee)
    r = bodies.radii
    safety = nlp_clearance_m(env)
    g, thr = [], []
    for i, k in self_rows(bodies, env):
        c = r[i] + r[k] + safety
        g.append(segment_segment_sq(*ends[i], *ends[k]) / c**2 - 1)
        thr.append((c + band_m) ** 2 / c**2 - 1)
        labels.append((names[i], names[k]))
    for ob in env.obstacles:
        for i, (a, b) in enumerate(ends):
            if ob.kind is ShapeKind.SPHERE:
                c = r[i] + ob.size_m[0] + safety
                g.append(point_segment_sq(ob.centre, a, b) / c**2 - 1)
                thr.append((c + band_m) ** 2 / c**2 - 1)
                labels.append((names[i], f"obstacle {ob.name}"))
                continue
            half = ca.sumsqr(b - a) / (2 * (COVER_POINTS - 1)) ** 2
            rad = ca.sqrt(r[i] ** 2 + half)
            scale = r[i] + safety + 1e-3
            for j in range(COVER_POINTS):
                p = a + (j / (COVER_POINTS - 1)) * (b - a)
                g.append((_sdf(ob, p) - rad - safety) / scale)
                thr.append(band_m / scale)
                labels.append((names[i], f"obstacle {ob.name}"))
    for i in bodies.moving:
        a, b = ends[i]
        for p in (a, b):
            if env.floor_z_m is not None:
                g.append(p[2] - env.floor_z_m - r[i] - safety)
                thr.append(band_m)
                labels.append((names[i], "floor"))
            sp = env.space
            if sp is None:
                continue
            if sp.kind is SpaceKind.BOX:
                c, s = np.cos(sp.yaw_rad), np.sin(sp.yaw_rad)
                rot = ca.DM([[c, -s, 0], [s, c, 0], [0, 0, 1]])
                local = rot.T @ (p - ca.DM(sp.position_m))
                half = ca.DM(np.asarray(sp.size_m) / 2 - r[i] - safety)
                g += [half - local, half + local]
                thr += [band_m] * 6
                labels += [(names[i], "installation space")] * 6
            else:
                lo, hi = sp.z_range_m
                inner = sp.radius_m - r[i] - safety
                dxy = p[:2] - ca.DM(sp.position_m[:2])
                g += [1 - ca.sumsqr(dxy) / inner**2, p[2] - lo - r[i] - safety,
                      hi - r[i] - safety - p[2]]
                # wall distance inner - |dxy| >= band  <=>  g >= 1 - (inner - band)^2 / inner^2
                wall = 1.0 if band_m >= inner else 1 - (inner - band_m) ** 2 / inner**2
                thr += [wall, band_m, band_m]
                labels += [(names[i], "installation space")] * 3
    if not g:
        return ca.SX(0, 1), np.zeros(0)
    return ca.vertcat(*g), np.array(thr, dtype=float)
