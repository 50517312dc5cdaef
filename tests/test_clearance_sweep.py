"""`bodies.sweep.pairs_below` (the active set's full-trajectory check) against the exhaustive
check (exact clearances on every sample, `RobotBodies.clearances`, which test_bodies_coal.py
checks against Coal): the same set of pairs on random chains, environments and smooth
motions, with bounds put where the pairs' clearances are (also exactly at a value between
anchors); and the motion bound is what makes it so (without it the sets differ)."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from synth_cli.bodies import InstallationSpace, RobotBodies, SpaceKind, frames_at, sweep
from synth_cli.symbolic import build_model
from tests.chains import random_chain
from tests.test_bodies_coal import _random_environment, _settings


def _exhaustive(bodies, a, b, env, bound) -> set:
    cl = bodies.clearances(a, b, env, below=bound)
    return {lab for lab, low in zip(cl.labels, cl.minimum() < bound) if low}


@functools.cache
def _cases() -> list:
    """(bodies, a, b, env, per-pair exact clearances (S, K)) of random chains moving along
    smooth random joint paths (fast ones: the bodies move centimetres between anchors)."""
    out = []
    for seed in range(6):
        rng = np.random.default_rng(300 + seed)
        chain, rho = random_chain(rng)
        bodies = RobotBodies(chain, _settings(rng), payload_com_m=rng.uniform(-0.1, 0.1, 3))
        space = (InstallationSpace(SpaceKind.BOX, tuple(rng.uniform(-0.2, 0.2, 3)),
                                   tuple(rng.uniform(1.0, 2.5, 3)), yaw_rad=0.4)
                 if seed % 2 else
                 InstallationSpace(SpaceKind.CYLINDER, (0.1, -0.05, 0.0),
                                   radius_m=float(rng.uniform(0.6, 1.5)), z_range_m=(-0.8, 1.0)))
        env = dataclasses.replace(_random_environment(rng), space=space)
        s = int(rng.integers(100, 260))
        t = np.linspace(0.0, 1.0, s)[:, None]
        q = (rng.uniform(-math.pi, math.pi, chain.n)
             + sum(rng.uniform(-1.5, 1.5, chain.n) * np.sin(2 * math.pi * f * t
                                                             + rng.uniform(0, 6, chain.n))
                   for f in (0.5, 1.0, 2.0)))
        a, b = bodies.endpoints(*frames_at(build_model(chain), q, rho))
        out.append((bodies, a, b, env, bodies.clearances(a, b, env).values))
    return out


def test_pairs_below_equal_the_exhaustive_check():
    decided = {"in": 0, "out": 0}
    inner = 0
    for bodies, a, b, env, exact in _cases():
        s = a.shape[0]
        rng = np.random.default_rng(s)
        mins = exact.min(axis=0)[rng.permutation(exact.shape[1])[:4]]
        # bounds at some pairs' minima (and just above / below them), at quantiles of all
        # values, and exactly at values of a sample between anchors
        bounds = np.r_[mins, mins + 1e-12, mins - 1e-12, np.quantile(exact, [0.05, 0.5]),
                       rng.choice(exact[7], 2), 0.01]
        for bound in bounds:
            ref = _exhaustive(bodies, a, b, env, float(bound))
            for stride in (1, 7, sweep.STRIDE, 1000):
                assert sweep.pairs_below(bodies, a, b, env, float(bound), stride) == ref
            decided["in"] += len(ref)
            decided["out"] += len(bodies.pair_labels(env)) - len(ref)
        for j in range(exact.shape[1]):  # a pair whose minimum lies between anchors
            inner += int(np.argmin(exact[:, j]) % sweep.STRIDE != 0)
    assert decided["in"] > 100 and decided["out"] > 100 and inner > 30


def test_without_the_motion_bound_the_sets_differ(monkeypatch):
    """With the bodies' paths between anchors taken as zero (only the anchors' values),
    pairs that come below the bound only between anchors are missed: the bound is needed
    (and this test's cases can tell)."""
    cases = _cases()
    monkeypatch.setattr(sweep, "_paths", lambda a, b, anchors: np.zeros(
        (np.unique(anchors).size - 1, a.shape[1])))
    missed = 0
    for bodies, a, b, env, exact in cases:
        for bound in exact.min(axis=0)[:8] + 1e-12:
            ref = _exhaustive(bodies, a, b, env, float(bound))
            missed += len(ref - sweep.pairs_below(bodies, a, b, env, float(bound)))
    assert missed > 10


def test_non_finite_endpoints_as_the_exhaustive_check():
    bodies, a, b, env, exact = _cases()[0]
    a = a.copy()
    a[3] = np.nan
    for bound in np.r_[exact.min(axis=0)[:4], 0.01]:
        assert (sweep.pairs_below(bodies, a, b, env, float(bound))
                == _exhaustive(bodies, a, b, env, float(bound)))
