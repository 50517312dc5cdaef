"""The closed-form segment-box distance (bodies/distance.py `segment_box`) against the
golden-section search over the segment (`segment_min` of the box's signed distance, which
test_bodies_coal.py checks against Coal)."""

from __future__ import annotations

import numpy as np

from synth_cli.bodies import distance
from synth_cli.bodies.shapes import rot_rpy


def test_segment_box_equals_the_golden_section_search():
    """Random rotated boxes and segments (1/4 of them crossing the box), short and
    point-like segments, segments parallel to a box face: the same values, outside
    (closed form) and inside (the depth, in closed form as well)."""
    rng = np.random.default_rng(11)
    hits = 0
    for trial in range(60):
        rot = rot_rpy(*rng.uniform(-3, 3, 3)) if trial % 5 else np.eye(3)
        centre, half = rng.uniform(-1, 1, 3), rng.uniform(0.01, 0.5, 3)
        a = centre + rng.uniform(-1.5, 1.5, (200, 3))
        b = centre + rng.uniform(-1.5, 1.5, (200, 3))
        if trial % 4 == 0:
            b = a + rng.normal(scale=1e-4, size=a.shape)  # short
        if trial % 4 == 1:
            b = a.copy()  # points
        if trial % 4 == 2:
            b = a + rng.uniform(-1, 1, (200, 1)) * rot[:, trial % 3]  # along a box axis
        mine = distance.segment_box(a, b, rot, centre, half)
        ref = distance.segment_min(lambda p: distance.box_sdf(p, rot, centre, half), a, b)
        np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-12)
        hits += int(np.sum(ref < 0))
    assert hits > 100  # the inside branch is exercised
    one = distance.segment_box(np.array([2.0, 0, 0]), np.array([3.0, 0, 0]), np.eye(3),
                               np.zeros(3), np.full(3, 0.5))
    assert abs(float(one) - 1.5) < 1e-15  # unbatched input
