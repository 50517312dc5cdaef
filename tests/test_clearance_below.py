"""The checks' shortcuts of the exact clearances (bodies/robot.py): `clearances(below=)`
against the exact values (which test_bodies_coal.py checks against Coal), and the buffered
`frames_at` against the chain model's forward kinematics bit for bit."""

from __future__ import annotations

import math

import numpy as np

from synth_cli.bodies import RobotBodies, frames_at
from synth_cli.symbolic import build_model
from tests.chains import random_chain
from tests.test_bodies_coal import _random_environment, _settings


def test_clearances_below_are_exact_below_and_bounds_above():
    """Random chains and environments (boxes, cylinders, a ball): every value below `below`
    is the exact one; every other is >= below and <= the exact value; the pairs that fall
    below are the same."""
    shortcut = 0
    for seed in range(6):
        rng = np.random.default_rng(200 + seed)
        chain, rho = random_chain(rng)
        bodies = RobotBodies(chain, _settings(rng), payload_com_m=rng.uniform(-0.1, 0.1, 3))
        env = _random_environment(rng)
        q = rng.uniform(-math.pi, math.pi, (300, chain.n))
        q[0] = np.nan  # a failed configuration stays non-finite
        a, b = bodies.endpoints(*frames_at(build_model(chain), q, rho))
        exact = bodies.clearances(a, b, env).values
        for below in (-0.02, 0.0, 0.01, 0.3):
            fast = bodies.clearances(a, b, env, below=below).values
            fin = np.isfinite(exact)
            assert np.array_equal(np.isfinite(fast), fin)
            low = fin & (exact < below)
            assert np.array_equal(fast[low], exact[low])
            assert np.all(fast[fin & ~low] >= below)
            assert np.all(fast[fin] <= exact[fin] + 1e-12)  # a bound, up to rounding
            shortcut += int(np.sum(fast[fin] != exact[fin]))
    assert shortcut > 100  # the bound replaced exact values


def test_frames_at_equals_the_mapped_forward_kinematics():
    rng = np.random.default_rng(5)
    for _ in range(4):
        chain, rho = random_chain(rng)
        model = build_model(chain)
        for count in (1, 3, 50):
            q = rng.uniform(-math.pi, math.pi, (count, chain.n))
            rhos = rho + rng.normal(scale=0.01, size=(count, rho.size))
            for r in (rho, rhos):
                fr, ee = frames_at(model, q, r)
                f0, e0 = model.fk.map(count)(q.T, r.T if r.ndim == 2 else r)
                f0 = np.asarray(f0).reshape(4, count, chain.n + 1, 4).transpose(1, 2, 0, 3)
                e0 = np.asarray(e0).reshape(4, count, 4).transpose(1, 0, 2)
                assert np.array_equal(fr, f0) and np.array_equal(ee, e0)


def test_endpoints_equal_the_einsum_of_the_frames_bit_for_bit():
    """`RobotBodies.endpoints` sums R p + t term by term; the same values as the einsum it
    replaced (numpy's einsum on these operands adds the three products in order)."""
    def reference(bodies, frames, t_ee):
        allf = np.concatenate([np.asarray(frames, float), np.asarray(t_ee, float)[:, None]],
                              axis=1)

        def place(fi, pts):
            f = allf[:, fi]
            return np.einsum("sbij,bj->sbi", f[..., :3, :3], pts) + f[..., :3, 3]
        pa = np.array([b.point_a for b in bodies.bodies]).reshape(-1, 3)
        pb = np.array([b.point_b for b in bodies.bodies]).reshape(-1, 3)
        return (place([b.frame_a for b in bodies.bodies], pa),
                place([b.frame_b for b in bodies.bodies], pb))
    for seed in range(12):
        rng = np.random.default_rng(400 + seed)
        chain, rho = random_chain(rng)
        bodies = RobotBodies(chain, _settings(rng), payload_com_m=rng.uniform(-0.1, 0.1, 3))
        model = build_model(chain)
        for count in (1, 2, 7, 64, 1000):
            fr = frames_at(model, rng.uniform(-math.pi, math.pi, (count, chain.n)), rho)
            for got, ref in zip(bodies.endpoints(*fr), reference(bodies, *fr)):
                assert got.shape == ref.shape and np.array_equal(got, ref)
