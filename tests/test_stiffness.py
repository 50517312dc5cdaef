"""The accuracy model against closed forms: cantilever tubes, single joints with linear and
three-segment gear curves, a two-link planar arm by hand superposition; the batched evaluation
equals a per-design loop."""

from __future__ import annotations

import math

import numpy as np
import pytest

from synth_cli.chain import Chain, Joint, JointType, Placement
from synth_cli.regressors.stack import compute_stack
from synth_cli.selection.geometry import link_geometry, point_mass_column, tube_columns, tube_frame
from synth_cli.stiffness import ToolDeflection, TubeLoad, gear_twist
from synth_cli.stiffness.beam import distributed_bases, root_shift, tip_bases
from synth_cli.stiffness.curve import curve_coefficients, twist_bounds, twist_from, twist_into
from synth_cli.symbolic.inertia import barycentric_to_delta

G = 9.81
E, SHEAR = 68.9e9, 26.0e9
STIFF = (0.0, 0.0, 1e30, 1e30, 1e30)        # a rigid gear
RIGID = 0.0                                  # 1 / (E I) of a rigid tube


def _tube(big_r=0.02, small_r=0.017):
    area = math.pi * (big_r**2 - small_r**2)
    inertia = math.pi * (big_r**4 - small_r**4) / 4
    return area, inertia


def _static(chain, q):
    q = np.atleast_2d(q)
    z = np.zeros_like(q)
    return compute_stack(chain, chain.rho_vector(), q, z, z, [0.0, 0.0, -G])


def _model(stack, columns, tubes, payload=None):
    aug = np.column_stack(columns)
    return ToolDeflection(stack, aug, tubes, E, SHEAR, payload)


def _one_link(length, vertical_axis=True):
    """1R chain, the link along x of length L to the tool; joint axis vertical (z, no gravity
    torque) or horizontal (base rolled by 90 degrees)."""
    base = Placement() if vertical_axis else Placement(roll=math.pi / 2)
    return Chain("one", (Joint(JointType.R, theta="q"),), base=base, ee=Placement(x=length))


@pytest.mark.parametrize("load", ["force", "moment", "own_weight"])
def test_single_cantilever_tube(load):
    L, m = 0.4, 2.0
    chain = _one_link(L)
    stack = _static(chain, [0.3])
    geo = link_geometry(chain, chain.rho_vector())
    area, inertia = _tube()
    tube = TubeLoad(0, tube_frame(geo.tube_end[0]), L, (0,) if load == "own_weight" else ())
    ei = E * inertia
    if load == "force":          # point mass at the tip
        col, expected = point_mass_column([L, 0, 0]), m * G * L**3 / (3 * ei)
    elif load == "moment":       # a point mass e beyond the tip on a rigid arm: F and M = F e
        e = 0.1
        col = point_mass_column([L + e, 0, 0])
        expected = m * G * L**3 / (3 * ei) + m * G * e * L**2 / (2 * ei)
    else:                        # the tube's own weight, q = m g / L
        a, b = tube_columns(geo.tube_end[0])
        col = a + (0.02**2 + 0.017**2) * b
        expected = m * G * L**3 / (8 * ei)
    model = _model(stack, [col * m], [tube])
    d = model.evaluate(np.ones((1, 1)), [np.array([[x]]) for x in STIFF],
                       np.array([[1 / (E * area)]]), np.array([[1 / ei]]))
    dx = d.total[0, :, 0]
    assert dx[2] == pytest.approx(-expected, rel=1e-9)             # straight down
    assert abs(dx[0]) + abs(dx[1]) < 1e-9 * expected
    assert np.all(d.gear == 0)


def test_tip_and_distributed_bases_by_integration():
    """Tip twist from a load density p(s) = a + b s by direct integration of the cantilever
    influence functions equals the basis matrices applied to its root wrench."""
    L = 0.5
    s = np.linspace(0, L, 20001)
    for a, b in ((1.0, 0.0), (0.3, -2.0)):
        p = a + b * s
        w = np.gradient(s)
        defl = np.sum(p * s**2 * (3 * L - s) / 6 * w)
        slope = np.sum(p * s**2 / 2 * w)
        f, first = np.sum(p * w), np.sum(p * s * w)
        d_bend = distributed_bases(L)[1]
        twist = d_bend @ np.array([0, f, 0, 0, 0, first])       # p along y: M_z = G_y
        assert twist[1] == pytest.approx(defl, rel=1e-4)
        assert twist[5] == pytest.approx(slope, rel=1e-4)
        twist = d_bend @ np.array([0, 0, f, 0, -first, 0])      # p along z: M_y = -G_z
        assert twist[2] == pytest.approx(defl, rel=1e-4)
        assert twist[4] == pytest.approx(-slope, rel=1e-4)
    # tip force P_y given about the root (M_z = L P_y): the tip compliance's L^3 / 3
    b = tip_bases(L)[1] @ root_shift(L) @ np.array([0, 1.0, 0, 0, 0, L])
    assert b[1] == pytest.approx(L**3 / 3) and b[5] == pytest.approx(L**2 / 2)


@pytest.mark.parametrize("torque_nm", [5.0, 20.0, 60.0])
def test_single_joint_linear_and_three_segment_gear(torque_nm):
    L = 0.5
    chain = _one_link(L, vertical_axis=False)
    stack = _static(chain, [0.0])
    m = torque_nm / (G * L)
    col = point_mass_column([L, 0, 0]) * m
    model = _model(stack, [col], [])
    # size 32 curve of the Harmonic Drive manual's worked example: 60 Nm -> 7.15e-4 rad
    t1, t2, k1, k2, k3 = 29.0, 108.0, 6.7e4, 1.1e5, 1.2e5
    curves = [np.array([[x]]) for x in (t1, t2, k1, k2, k3)]
    d = model.evaluate(np.ones((1, 1)), curves, np.zeros((0, 1)), np.zeros((0, 1)))
    if torque_nm <= t1:
        phi = torque_nm / k1
    else:
        phi = t1 / k1 + (min(torque_nm, t2) - t1) / k2 + max(torque_nm - t2, 0) / k3
    assert np.linalg.norm(d.gear[0, :, 0]) == pytest.approx(L * phi, rel=1e-9)
    assert d.gear[0, 2, 0] < 0                                           # sags
    lin = model.evaluate(np.ones((1, 1)), [np.array([[x]]) for x in (0, 0, 5e4, 5e4, 5e4)],
                         np.zeros((0, 1)), np.zeros((0, 1)))
    assert np.linalg.norm(lin.gear[0, :, 0]) == pytest.approx(L * torque_nm / 5e4, rel=1e-9)


def test_manual_worked_example_of_the_gear_curve():
    assert gear_twist(60.0, 29, 108, 6.7e4, 1.1e5, 1.2e5) == pytest.approx(7.15e-4, abs=5e-7)
    assert gear_twist(-60.0, 29, 108, 6.7e4, 1.1e5, 1.2e5) == pytest.approx(-7.15e-4, abs=5e-7)


def test_two_link_planar_arm_by_hand_superposition():
    """Outstretched horizontal 2R arm (vertical plane), tubes, a drive at the elbow, payload."""
    l1, l2, m_t1, m_t2, m_d, m_p = 0.30, 0.25, 0.5, 0.4, 1.0, 3.0
    chain = Chain("two", (Joint(JointType.R, theta="q"), Joint(JointType.R, a=l1, theta="q")),
                  base=Placement(roll=math.pi / 2), ee=Placement(x=l2))
    stack = _static(chain, [0.0, 0.0])
    geo = link_geometry(chain, chain.rho_vector())
    rr = 0.02**2 + 0.017**2
    a1, b1 = tube_columns(geo.tube_end[0])
    a2, b2 = tube_columns(geo.tube_end[1])
    z10 = np.zeros(10)
    cols = [np.concatenate([(a1 + rr * b1) * m_t1, z10]),
            np.concatenate([z10, (a2 + rr * b2) * m_t2]),
            np.concatenate([point_mass_column(geo.joint_pos[1]) * m_d, z10]),
            np.concatenate([z10, barycentric_to_delta(m_p, [l2, 0, 0], np.zeros((3, 3)))])]
    tubes = [TubeLoad(0, tube_frame(geo.tube_end[0]), l1, (0,)),
             TubeLoad(1, tube_frame(geo.tube_end[1]), l2, (1,))]
    model = _model(stack, cols, tubes, payload=cols[3])
    area, inertia = _tube()
    ei = E * inertia
    k1, k2 = 2.9e4, 0.71e4
    curves = [np.array([[0.0], [0.0]])] * 2 + [np.array([[k1], [k2]])] * 3
    inv = np.full((2, 1), 1 / ei)
    d = model.evaluate(np.ones((4, 1)), curves, np.full((2, 1), 1 / (E * area)), inv)
    tau1 = G * (m_t1 * l1 / 2 + m_d * l1 + m_t2 * (l1 + l2 / 2) + m_p * (l1 + l2))
    tau2 = G * (m_t2 * l2 / 2 + m_p * l2)
    gear = tau1 / k1 * (l1 + l2) + tau2 / k2 * l2
    p1, m1, q1 = G * (m_d + m_t2 + m_p), G * (m_t2 * l2 / 2 + m_p * l2), G * m_t1 / l1
    d1 = p1 * l1**3 / (3 * ei) + m1 * l1**2 / (2 * ei) + q1 * l1**4 / (8 * ei)
    s1 = p1 * l1**2 / (2 * ei) + m1 * l1 / ei + q1 * l1**3 / (6 * ei)
    d2 = G * m_p * l2**3 / (3 * ei) + G * m_t2 / l2 * l2**4 / (8 * ei)
    axial = 0.0                                   # loads are transverse to both tubes
    assert -d.gear[0, 2, 0] == pytest.approx(gear, rel=1e-9)
    assert -d.link[0, 2, 0] == pytest.approx(d1 + s1 * l2 + d2 + axial, rel=1e-9)
    # payload-induced part: the same sums with the payload's share only
    gear_p = G * m_p * (l1 + l2) / k1 * (l1 + l2) + G * m_p * l2 / k2 * l2
    link_p = (G * m_p * (l1**3 / 3 + l2 * l1**2 / 2) + G * m_p * l2 * (l1**2 / 2 + l1 * l2)
              + G * m_p * l2**3 / 3) / ei
    assert -d.payload[0, 2, 0] == pytest.approx(gear_p + link_p, rel=1e-9)
    # tool compliance along z: the gear's tangent compliances and the tubes' tip compliances
    c = model.tool_compliance(0, d.torque[0, :, 0], [x[:, 0] for x in curves],
                              np.full(2, 1 / (E * area)), np.full(2, 1 / ei))
    hand = ((l1 + l2)**2 / k1 + l2**2 / k2 + (l1**3 / 3 + l1**2 * l2 + l1 * l2**2) / ei
            + l2**3 / (3 * ei))
    assert c[2, 2] == pytest.approx(hand, rel=1e-9)


def test_report_natural_frequency_encoder_and_stiffness_of_one_joint():
    from synth_cli.stiffness.report import accuracy_report

    L, m, k = 0.5, 4.0, 2.0e4
    chain = _one_link(L, vertical_axis=False)
    stack = _static(chain, [[0.0], [0.4], [-0.3]])
    aug = np.column_stack([point_mass_column([L, 0, 0]) * m])
    model = ToolDeflection(stack, aug, [], E, SHEAR, None)
    rep = accuracy_report(model, stack, aug, [1.0], [[0.0], [0.0], [k], [k], [k]], [], [],
                          [math.radians(4 / 60)], [j.type for j in chain.joints])
    assert rep.natural_frequency_hz[0] == pytest.approx(math.sqrt(k / (m * L**2)) / (2 * math.pi))
    assert rep.encoder_error_m == pytest.approx(L * 7 / 3600 * math.pi / 180)
    assert rep.worst_sample == 0                          # horizontal: the largest gravity torque
    assert rep.max_deviation_m == pytest.approx(m * G * L / k * L, rel=1e-9)
    assert rep.tool_stiffness_n_m == pytest.approx(k / L**2, rel=1e-9)
    assert rep.backlash_m == 0                          # the torque never changes sign


def test_buffered_gear_curve_is_bit_identical_and_odd():
    """`twist_into` (loop 3's buffered curve) equals `twist_from` bit for bit, and the curve is
    exactly odd (phi(-x) = -phi(x) bitwise), which lets `ToolDeflection.worst` carry the
    torque signs on J(t) instead of on the torques."""
    rng = np.random.default_rng(3)
    k, n, p = 9, 4, 6
    tau = rng.normal(0, 80, size=(k, n, p))
    t1 = rng.uniform(5, 40, size=(n, p))
    t2 = t1 + rng.uniform(5, 60, size=(n, p))
    k1, k2, k3 = np.sort(rng.uniform(1e4, 1e5, size=(3, n, p)), axis=0)   # stiffening
    t1[0], t2[0] = 0.0, 0.0                                       # a linear drive
    coef = [x[None] for x in curve_coefficients(t1, t2, k1, k2, k3)]
    ref = twist_from(tau, coef)
    np.testing.assert_allclose(ref, gear_twist(tau, t1, t2, k1, k2, k3), rtol=1e-12, atol=0)
    bounds = twist_bounds(coef, (k + 3, n, p))                    # longer than the block
    out, tmp = np.empty_like(tau), np.empty_like(tau)
    assert twist_into(tau, bounds, out, tmp) is out
    assert np.array_equal(out, ref)
    assert np.array_equal(twist_from(-tau, coef), -ref)
