"""Random chains for tests: R and P joints, free lengths and angles, base and tool placement."""

from __future__ import annotations

import math

import numpy as np

from synth_cli.chain import Chain, Joint, JointType, Placement
from synth_cli.symbolic.inertia import barycentric_to_delta


def random_chain(rng: np.random.Generator, n: int | None = None, name: str = "rand"):
    """(chain, rho) with about half of the entries free parameters."""
    n = n or int(rng.integers(2, 8))
    rho: dict[str, float] = {}

    def entry(key, i, kind):
        if rng.random() < 0.35:
            return 0.0
        value = (rng.uniform(-math.pi, math.pi) if kind == "angle"
                 else rng.uniform(-0.6, 0.6))
        if kind == "angle" and rng.random() < 0.5:
            value = float(rng.choice([math.pi / 2, -math.pi / 2, math.pi]))
        if rng.random() < 0.5:
            rho[f"{key}{i}"] = value
            return f"{key}{i}"
        return value

    joints = []
    for i in range(1, n + 1):
        jt = JointType.P if rng.random() < 0.3 else JointType.R
        kw = dict(alpha=entry("alpha", i, "angle"), a=entry("a", i, "length"),
                  offset=float(rng.uniform(-1, 1)))
        if jt is JointType.R:
            kw.update(theta="q", d=entry("d", i, "length"))
        else:
            kw.update(theta=entry("theta", i, "angle"), d="q")
        if rng.random() < 0.2:
            kw.update(beta=entry("beta", i, "angle"), b=entry("b", i, "length"))
        joints.append(Joint(jt, **kw))
    base = Placement(x=entry("base_x", "", "length"), y=0.3, z=entry("base_z", "", "length"),
                     roll=entry("base_roll", "", "angle"), pitch=0.2,
                     yaw=entry("base_yaw", "", "angle"))
    ee = Placement(x=0.05, z=entry("tool_z", "", "length"), pitch=entry("tool_p", "", "angle"))
    chain = Chain(name, tuple(joints), base=base, ee=ee, nominal=rho)
    return chain, np.array(chain.rho_vector())


def random_delta(rng: np.random.Generator, n: int) -> np.ndarray:
    """Physically consistent inertial parameters: positive masses, SPD inertias."""
    parts = []
    for _ in range(n):
        a = rng.normal(size=(3, 3)) * 0.1
        parts.append(barycentric_to_delta(rng.uniform(0.5, 5.0), rng.uniform(-0.2, 0.2, 3),
                                          a @ a.T + 0.01 * np.eye(3)))
    return np.concatenate(parts)


def random_state(rng: np.random.Generator, n: int):
    return rng.uniform(-np.pi, np.pi, n), rng.uniform(-2, 2, n), rng.uniform(-4, 4, n)


def random_gravity(rng: np.random.Generator) -> np.ndarray:
    g = rng.normal(size=3)
    return 9.81 * g / np.linalg.norm(g)
