"""Which checked pairs come below a bound anywhere on a sampled motion, with exact distances
only where the answer needs them (the active set's full-trajectory check, loop 2).

`pairs_below(bodies, a, b, env, bound)` returns the same labels as the exhaustive check
{label k: min over samples of `bodies.clearances(a, b, env, below=bound).values[:, k]
< bound}; it computes exact values only at every STRIDE-th sample (the anchors, the last
sample included) and inside the intervals between anchors that a bound does not decide.

Why the answer is the same. Every clearance `RobotBodies.clearances` computes is
1-Lipschitz in each body's axis segment: moving every point of a segment by at most delta
(an endpoint motion of at most delta does that: a point (1 - t) a + t b moves by at most
max(|da|, |db|)) changes the segment's distance to a fixed set (a box or cylinder obstacle's
signed distance, a sphere, the floor, the boundary of the installation space) by at most
delta, and the distance between two segments by at most delta_1 + delta_2 (the distance
between sets changes by at most the Hausdorff distances moved). Body i's motion between two
samples is at most its path length P_i, the sum over the steps between neighbouring samples
of max(|da|, |db|) (measured on the samples' endpoints, not assumed from the trajectory).
For a sample s between anchors t0 and t1 with values v0, v1 and P = P_i + P_k over [t0, t1]
(P_k = 0 for the environment), the path from t0 to s is some x in [0, P] and the one from s
to t1 at most P - x, so the true clearance at s is at least max(v0 - x, v1 - P + x) >=
min over x in [0, P] = max((v0 + v1 - P) / 2, max(v0, v1) - P). An anchor's value is the
exact one or, where `below` let the check skip it (`clearances`: boxes and cylinders), a
lower bound of it that is >= the bound: a lower bound serves as well. Then, per pair:
- some anchor value below bound - MARGIN_M: the exhaustive check has the same value there
  (the same function of the same endpoints; shapes of the batch move it by rounding at
  most) and reports the pair;
- every anchor value and every interval's bound >= bound + MARGIN_M: every value the
  exhaustive check computes there is >= bound (an exact value is the true distance up to
  rounding; the golden-section minimum of a cylinder is never below it and above it by
  < 1e-12 m; a value the shortcut bounds is >= bound by construction), so it does not
  report the pair;
- otherwise the samples inside the intervals whose bound is below bound + MARGIN_M are
  computed exactly; any value below bound - MARGIN_M reports the pair, all of them (and all
  anchors) >= bound + MARGIN_M rule it out, and in the rare remaining case (a value within
  MARGIN_M of the bound) the pair's values on every sample are computed as the exhaustive
  check computes them.
MARGIN_M (1e-9 m) is far above the rounding of metre-sized distances (1e-15 m) and of the
golden-section search, so the result is the exhaustive check's set. Non-finite values decide
nothing (comparisons with NaN fail: such a pair is computed in full); non-finite endpoints
anywhere, or fewer than 3 samples, take the exhaustive check itself.
"""

from __future__ import annotations

import numpy as np

STRIDE = 20
MARGIN_M = 1e-9


def _values(bodies, label, a, b, env, below):
    """The clearances of one pair on every sample, as `RobotBodies.clearances(...,
    below=below)` computes them (its column of `label`: `RobotBodies.pair_clearance`)."""
    with np.errstate(all="ignore"):
        return bodies.pair_clearance(label, a, b, env, below=below)


def _entries(bodies, other, first, second, samples, a, b, env, below):
    """Clearances of the pairs (body first[e], `other`) (a body pair: (first[e],
    second[e])) at the samples samples[e], one batched call for all entries e; per entry
    the same function of the same endpoints as `RobotBodies.clearances(..., below=below)`."""
    r = bodies.radii
    with np.errstate(all="ignore"):
        if second is not None:
            d = bodies.axis_distance(other, a[samples, first], b[samples, first], env,
                                     a[samples, second], b[samples, second])
            return d - r[first] - r[second]
        d = bodies.axis_distance(other, a[samples, first], b[samples, first], env,
                                 exact_below=below + r[first])
    return d - r[first]


def _paths(a, b, anchors):
    """(A - 1, nb): per interval between neighbouring anchors and body, the larger path
    length of the two endpoints over the interval's samples (sums of the steps between
    samples: at least the motion between any two samples of the interval)."""
    da, db = np.diff(a, axis=0), np.diff(b, axis=0)
    step = np.sqrt(np.maximum(np.einsum("sbi,sbi->sb", da, da),
                              np.einsum("sbi,sbi->sb", db, db)))
    return np.add.reduceat(step, anchors[:-1], axis=0)


def pairs_below(bodies, a: np.ndarray, b: np.ndarray, env, bound: float,
                stride: int = STRIDE) -> set:
    """The labels (`RobotBodies.pair_labels(env)`) whose clearance falls below `bound` on any
    sample of the endpoints a, b (S, nb, 3) (the module docstring)."""
    labels = bodies.pair_labels(env)
    s = a.shape[0]
    if not labels or s == 0:
        return set()
    if s < 3 or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        return {lab for lab in labels if np.min(_values(bodies, lab, a, b, env, bound)) < bound}
    anchors = np.unique(np.r_[np.arange(0, s, max(int(stride), 1)), s - 1])
    path = _paths(a, b, anchors)
    inner = np.diff(anchors) - 1  # samples strictly inside each interval
    index = {name: i for i, name in enumerate(bodies.names)}
    groups: dict = {}  # other (a body pair: None) -> label positions
    for j, (_, other) in enumerate(labels):
        groups.setdefault(None if other in index else other, []).append(j)
    out = set()
    for other, js in groups.items():
        first = np.array([index[labels[j][0]] for j in js])
        second = None if other is not None else np.array([index[labels[j][1]] for j in js])
        kind = other if other is not None else labels[js[0]][1]
        na, nl = anchors.size, len(js)
        at = _entries(bodies, kind, np.tile(first, na), None if second is None else
                      np.tile(second, na), np.repeat(anchors, nl), a, b, env,
                      bound).reshape(na, nl)
        hit = np.any(at < bound - MARGIN_M, axis=0)
        unsure = np.any(~(at >= bound + MARGIN_M), axis=0)  # an anchor within the margin
        p = path[:, first] + (0.0 if second is None else path[:, second])  # (A - 1, nl)
        v0, v1 = at[:-1], at[1:]
        low = np.maximum((v0 + v1 - p) / 2, np.maximum(v0, v1) - p)
        # intervals (with samples inside) that the bound does not rule out, of labels the
        # anchors have not decided
        iv, ls = np.nonzero(~(low >= bound + MARGIN_M) & (inner > 0)[:, None] & ~hit)
        if iv.size:
            counts = inner[iv]
            starts = np.repeat(anchors[iv] + 1 - np.cumsum(counts) + counts, counts)
            ss = starts + np.arange(counts.sum())
            le = np.repeat(ls, counts)
            v = _entries(bodies, kind, first[le], None if second is None else second[le],
                         ss, a, b, env, bound)
            np.logical_or.at(hit, le, v < bound - MARGIN_M)
            np.logical_or.at(unsure, le, ~(v >= bound + MARGIN_M))
        for c, j in enumerate(js):
            if hit[c] or (unsure[c] and np.min(
                    _values(bodies, labels[j], a, b, env, bound)) < bound):
                out.add(labels[j])
    return out
