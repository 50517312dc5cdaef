"""Forward kinematics, Jacobian and its derivative: closed-form and finite-difference checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from chains import random_chain, random_state
from synth_cli.chain import Chain, Joint, JointType, Placement
from synth_cli.symbolic import build_model


def _rotation_log(r: np.ndarray) -> np.ndarray:
    """Axis-angle vector of a small rotation (for finite differences of orientation)."""
    return 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])


def test_planar_3r_closed_form():
    chain = Chain("p3r", (Joint(JointType.R, theta="q"), Joint(JointType.R, a="l1", theta="q"),
                          Joint(JointType.R, a="l2", theta="q")),
                  ee=Placement(x="l3"), nominal={"l1": 0.5, "l2": 0.4, "l3": 0.3})
    model = build_model(chain)
    rng = np.random.default_rng(3)
    rho = [0.5, 0.4, 0.3]
    for _ in range(10):
        q = rng.uniform(-np.pi, np.pi, 3)
        t = np.array(model.fk(q, rho)[1])
        c1, c12, c123 = np.cos(q[0]), np.cos(q[0] + q[1]), np.cos(q.sum())
        s1, s12, s123 = np.sin(q[0]), np.sin(q[0] + q[1]), np.sin(q.sum())
        x = 0.5 * c1 + 0.4 * c12 + 0.3 * c123
        y = 0.5 * s1 + 0.4 * s12 + 0.3 * s123
        np.testing.assert_allclose(t[:3, 3], [x, y, 0.0], atol=1e-14)
        np.testing.assert_allclose(t[:2, :2], [[c123, -s123], [s123, c123]], atol=1e-14)
        jac = np.array(model.jacobian(q, rho))
        ref = np.array([[-y, -(y - 0.5 * s1), -0.3 * s123],
                        [x, x - 0.5 * c1, 0.3 * c123]])
        np.testing.assert_allclose(jac[:2], ref, atol=1e-14)
        np.testing.assert_allclose(jac[5], [1, 1, 1], atol=1e-14)
        np.testing.assert_allclose(jac[2:5], 0, atol=1e-14)


def test_prismatic_offset_and_base_placement():
    """A P joint along base z with offset, base shifted and turned: closed form."""
    chain = Chain("p", (Joint(JointType.P, d="q", offset=0.2),),
                  base=Placement(x=1.0, y=2.0, z=0.5, roll=math.pi / 2))
    t = np.array(build_model(chain).fk([0.3], [])[1])
    # roll about x by 90 deg turns base z into world -y
    np.testing.assert_allclose(t[:3, 3], [1.0, 2.0 - 0.5, 0.5], atol=1e-14)


@pytest.mark.parametrize("seed", range(8))
def test_jacobian_and_derivative_against_finite_differences(seed):
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng)
    model = build_model(chain)
    q, qd, _ = random_state(rng, chain.n)
    h = 1e-6

    def pose(qq):
        t = np.array(model.fk(qq, rho)[1])
        return t[:3, 3], t[:3, :3]

    p0, r0 = pose(q)
    jac = np.array(model.jacobian(q, rho))
    for k in range(chain.n):
        dq = np.zeros(chain.n)
        dq[k] = h
        (pp, rp), (pm, rm) = pose(q + dq), pose(q - dq)
        np.testing.assert_allclose((pp - pm) / (2 * h), jac[:3, k], atol=1e-8)
        np.testing.assert_allclose(_rotation_log(rp @ rm.T) / (2 * h), jac[3:, k], atol=1e-8)
    # d/dt (J(q(t)) qd) at t = 0 along q(t) = q + t qd, qd constant
    jdqd = np.array(model.jdot_qd(q, qd, rho)).ravel()
    jp = np.array(model.jacobian(q + h * qd, rho))
    jm = np.array(model.jacobian(q - h * qd, rho))
    np.testing.assert_allclose((jp - jm) @ qd / (2 * h), jdqd, atol=1e-7)
