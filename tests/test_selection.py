"""Loop 3 evaluation: delta assembly by hand, the batched evaluator against a straightforward
per-design reference, every constraint on a hand-made case, and the reported results."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loop3_cases import catalogs, gear, linear, motor, sine_trajectory
from synth_cli.catalog import load_catalogs
from synth_cli.chain import Chain, Joint, JointType, Placement
from synth_cli.regressors import regressor_stack
from synth_cli.robots import reference_chain
from synth_cli.selection import (Payload, SelectionSettings, design_problem, select_drivetrain)
from synth_cli.symbolic import barycentric_to_delta, build_model, compiled

G = np.array([0.0, 0.0, -9.81])


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


@pytest.fixture(scope="module")
def scara_stack():
    chain = reference_chain("scara")
    t, q, qd, qdd = sine_trajectory(4, 160, [1.2, 1.5, 0.08, 2.0], offset=[0, 0, 0.1, 0])
    qd[:7] = 0.0                                   # a rest phase: motoring factor at qd = 0
    return regressor_stack(chain, chain.rho_vector(), q, qd, qdd, G, t, cache=False)


PAYLOAD = Payload(1.5, (0.01, -0.02, 0.03), (2e-3, 1e-4, 0.0, 3e-3, 0.0, 4e-3))


def _tube_delta(end, od, wall, density):
    length = np.linalg.norm(end)
    big, small = od / 2, od / 2 - wall
    m = density * math.pi * (big**2 - small**2) * length
    axial, trans = m * (big**2 + small**2) / 2, m * (3 * (big**2 + small**2) + length**2) / 12
    u = end / length
    inertia = trans * (np.eye(3) - np.outer(u, u)) + axial * np.outer(u, u)
    return barycentric_to_delta(m, end / 2, inertia), m


def test_delta_assembly_by_hand(scara_stack, cat):
    pr = design_problem(scara_stack, cat, PAYLOAD)
    sp = pr.space
    # SCARA: joint 2 at a2 on link 1, joint 3 at (a3, 0, offset) on link 2, joint 4 at d4 on link 3
    assert np.allclose(sp.geometry.joint_pos[1:], [[0.35, 0, 0], [0.25, 0, 0.1], [0, 0, 0.05]])
    assert sp.tube_links == (0, 1, 2)
    x = np.array([3, 5, 7, 20, 2, 1, 11, 30, 4, 2, 0, 3, 7, 4])
    mats = cat.tubes.material("Al 6061-T6")
    expect = np.zeros(40)
    total = 0.0
    for j in range(4):
        trans = (cat.gears if j != 2 else cat.linear_drives)[x[2 * j + 1]]
        motor = cat.motors[x[2 * j]]
        total += motor.mass_kg + trans.mass_kg
        if j > 0:          # drive j+1 on link j: two solid cylinders about z_{j+1} at O_{j+1}
            u = sp.geometry.joint_axis[j]
            for part in (motor, trans):
                m, r, length = part.mass_kg, part.diameter_m / 2, part.length_m
                ic = (m * (3 * r**2 + length**2) / 12 * (np.eye(3) - np.outer(u, u))
                      + m * r**2 / 2 * np.outer(u, u))
                expect[10 * (j - 1):10 * j] += barycentric_to_delta(
                    m, sp.geometry.joint_pos[j], ic)
    for k, i in enumerate(sp.tube_links):
        od = cat.tubes.outer_diameters_m[x[8 + 2 * k]]
        wall = cat.tubes.wall_thicknesses_m[x[9 + 2 * k]]
        d, m = _tube_delta(sp.geometry.tube_end[i], od, wall, mats.density_kg_m3)
        expect[10 * i:10 * i + 10] += d
        total += m
    ic = np.array([[2e-3, 1e-4, 0], [1e-4, 3e-3, 0], [0, 0, 4e-3]])
    expect[30:] += barycentric_to_delta(1.5, [0.01, -0.02, 0.03], ic)
    assert np.allclose(sp.delta(x[None])[:, 0], expect, rtol=1e-12, atol=1e-15)
    assert pr.evaluate(x[None]).mass_kg[0] == pytest.approx(total, rel=1e-12)


def reference_constraints(stack, pr, x, safety_factor=2.0):
    """Straightforward per-design evaluation: direct inverse dynamics and wrenches with the
    design's delta, motor torque by power-flow direction per sample, stresses per sample."""
    sp, cat = pr.space, pr.space.catalogs
    model = build_model(stack.chain)
    delta = sp.delta(x[None])[:, 0]
    args = (stack.q, stack.qd, stack.qdd, stack.rho, stack.gravity, delta)
    tau = compiled(model.invdyn)(*args)
    wrench = compiled(model.wrench)(*args)
    out, energy = {}, 0.0
    for j, jt in enumerate(sp.types):
        mot = cat.motors[x[2 * j]]
        tr = (cat.gears if jt is JointType.R else cat.linear_drives)[x[2 * j + 1]]
        r = tr.ratio
        j_in = mot.rotor_inertia_kgm2 + (tr.input_inertia_kgm2 if jt is JointType.R
                                         else tr.inertia_kgm2)
        tot = tau[:, j] + r**2 * j_in * stack.qdd[:, j]
        power = tot * stack.qd[:, j]
        tm = np.where(power < 0, tot * tr.efficiency / r, tot / (r * tr.efficiency))
        energy += np.trapezoid(np.maximum(power, 0) / tr.efficiency, stack.t)
        speed = r * np.abs(stack.qd[:, j]).max()
        k = j + 1
        out[f"motor_peak{k}"] = np.abs(tm).max() / mot.peak_torque_nm - 1
        out[f"motor_rms{k}"] = np.sqrt(np.mean(tm**2)) / mot.rated_torque_nm - 1
        out[f"motor_speed{k}"] = speed / mot.max_speed_rad_s - 1
        if jt is JointType.R:
            out[f"gear_speed{k}"] = speed / tr.max_input_speed_rad_s - 1
            out[f"gear_repeated_peak{k}"] = np.abs(tau[:, j]).max() / tr.repeated_peak_torque_nm - 1
            out[f"gear_rated{k}"] = np.sqrt(np.mean(tau[:, j] ** 2)) / tr.rated_torque_nm - 1
        else:
            out[f"drive_speed{k}"] = np.abs(stack.qd[:, j]).max() / tr.max_speed_m_s - 1
            out[f"drive_peak_force{k}"] = np.abs(tau[:, j]).max() / tr.peak_force_n - 1
            out[f"drive_rated_force{k}"] = np.sqrt(np.mean(tau[:, j] ** 2)) / tr.rated_force_n - 1
    mat = cat.tubes.material("Al 6061-T6")
    for k, i in enumerate(sp.tube_links):
        big = cat.tubes.outer_diameters_m[x[2 * sp.n + 2 * k]] / 2
        small = big - cat.tubes.wall_thicknesses_m[x[2 * sp.n + 2 * k + 1]]
        area = math.pi * (big**2 - small**2)
        w_b = math.pi * (big**4 - small**4) / (4 * big)
        u = sp.geometry.tube_end[i] / np.linalg.norm(sp.geometry.tube_end[i])
        f, m = wrench[:, 6 * i:6 * i + 3], wrench[:, 6 * i + 3:6 * i + 6]
        axial, torsion = f @ u, m @ u
        bend = np.linalg.norm(m - np.outer(torsion, u), axis=1)
        sigma = np.abs(axial) / area + bend / w_b          # outer fibre: no transverse shear
        tau_s = np.abs(torsion) / (2 * w_b)
        vm = np.sqrt(sigma**2 + 3 * tau_s**2).max()
        out[f"stress{i + 1}"] = vm / (mat.yield_strength_pa / safety_factor) - 1
    return out, energy


@pytest.mark.parametrize("dtype,tol", [("float64", 1e-9), ("float32", 2e-4)])
def test_batched_evaluation_equals_per_design_reference(scara_stack, cat, dtype, tol):
    settings = SelectionSettings(objectives="mass,energy", dtype=dtype, chunk=7)
    pr = design_problem(scara_stack, cat, PAYLOAD, settings)
    rng = np.random.default_rng(3)
    X = rng.integers(0, pr.space.upper, size=(12, pr.space.n_genes))
    e = pr.evaluate(X)
    for k, x in enumerate(X):
        ref, energy = reference_constraints(scara_stack, pr, x)
        got = dict(zip(e.names, e.G[k]))
        assert set(got) == set(ref)
        for name, value in ref.items():        # compare the values, not the offsets by -1
            assert got[name] + 1 == pytest.approx(value + 1, rel=tol), name
        assert e.energy_j[k] == pytest.approx(energy, rel=max(tol, 1e-12))


# -- hand-made cases: one constraint at a time --------------------------------------------
L, M_P, OD, WALL, RHO = 0.5, 2.0, 0.04, 0.002, 2700.0
M_T = RHO * math.pi * ((OD / 2) ** 2 - (OD / 2 - WALL) ** 2) * L
PENDULUM = Chain("pendulum", (Joint(JointType.R, theta="q"),),
                 base=Placement(roll=math.pi / 2), ee=Placement(x=L))
LIFT = Chain("lift", (Joint(JointType.P, d="q"),), ee=Placement(x=0.3))
BIG = 1e9


def _static_stack(chain):
    n = 50
    z = np.zeros((n, 1))
    return regressor_stack(chain, [], z, z, z, G, np.linspace(0, 1, n), cache=False)


def _moving_stack(chain, amp):
    t, q, qd, qdd = sine_trajectory(1, 101, amp, period_s=1.0)
    return regressor_stack(chain, [], q, qd, qdd, G, t, cache=False)


def _result(stack, cats):
    pr = design_problem(stack, cats, Payload(M_P), SelectionSettings(population=4))
    e = pr.evaluate(np.zeros((1, pr.space.n_genes), dtype=int))
    res = select_drivetrain(stack, cats, Payload(M_P), np.random.default_rng(0),
                            SelectionSettings(population=4, generations=2))
    return dict(zip(e.names, e.G[0])), bool(e.feasible[0]), res


def _pendulum_parts(limit_name, limit, r=50.0, eta=0.8):
    m = dict(rated=BIG, peak=BIG, speed=BIG)
    g = dict(ratio=r, rated=BIG, peak=BIG, speed=BIG, eta=eta)
    y = BIG
    if limit_name == "motor_peak1":
        m["peak"] = limit
    elif limit_name == "motor_rms1":
        m["rated"] = limit
    elif limit_name == "motor_speed1":
        m["speed"] = limit
    elif limit_name == "gear_speed1":
        g["speed"] = limit
    elif limit_name == "gear_repeated_peak1":
        g["peak"] = limit
    elif limit_name == "gear_rated1":
        g["rated"] = limit
    elif limit_name == "stress1":
        y = limit * 2.0                        # default safety factor 2
    return catalogs([motor(**m)], [gear(**g)], od=(OD,), wall=(WALL,), density=RHO, yield_pa=y)


def _hand_static_values(r=50.0, eta=0.8):
    moment = 9.81 * (M_P * L + M_T * L / 2)        # horizontal arm at q = 0
    big, small = OD / 2, OD / 2 - WALL
    vm = moment / (math.pi * (big**4 - small**4) / (4 * big))   # pure bending, M / W_b
    tm = moment / (r * eta)                        # at rest: the motoring factor
    return {"motor_peak1": tm, "motor_rms1": tm, "gear_repeated_peak1": moment,
            "gear_rated1": moment, "stress1": vm}


@pytest.mark.parametrize("name", ["motor_peak1", "motor_rms1", "gear_repeated_peak1",
                                  "gear_rated1", "stress1"])
def test_each_static_constraint_on_a_hand_made_pendulum(name):
    stack = _static_stack(PENDULUM)
    value = _hand_static_values()[name]
    for factor, feasible in ((1 - 1e-3, False), (1 + 1e-3, True)):
        g, ok, res = _result(stack, _pendulum_parts(name, value * factor))
        assert g[name] == pytest.approx(1 / factor - 1, rel=1e-6, abs=1e-9)
        assert ok is feasible and res.feasible is feasible
        assert (res.best is None) is (not feasible)
        assert res.closest.feasible is feasible
        others = {k: v for k, v in g.items() if k != name}
        assert max(others.values()) < 0


@pytest.mark.parametrize("name", ["motor_speed1", "gear_speed1"])
def test_each_speed_constraint_on_a_hand_made_pendulum(name):
    stack = _moving_stack(PENDULUM, 0.5)
    speed = 50.0 * np.abs(stack.qd).max()
    assert speed == pytest.approx(50.0 * 0.5 * 2 * math.pi, rel=1e-12)
    for factor, feasible in ((1 - 1e-3, False), (1 + 1e-3, True)):
        g, ok, res = _result(stack, _pendulum_parts(name, speed * factor))
        assert g[name] == pytest.approx(1 / factor - 1, rel=1e-9)
        assert ok is feasible and res.feasible is feasible


@pytest.mark.parametrize("name", ["drive_peak_force1", "drive_rated_force1", "drive_speed1",
                                  "motor_peak1"])
def test_linear_drive_constraints_on_a_hand_made_lift(name):
    moving = name == "drive_speed1"
    stack = _moving_stack(LIFT, 0.05) if moving else _static_stack(LIFT)
    force = 9.81 * (M_P + RHO * math.pi * ((OD / 2) ** 2 - (OD / 2 - WALL) ** 2) * 0.3)
    lead, eta = 0.01, 0.9
    value = {"drive_peak_force1": force, "drive_rated_force1": force,
             "drive_speed1": np.abs(stack.qd).max(),
             "motor_peak1": force * lead / (2 * math.pi * eta)}[name]
    for factor, feasible in ((1 - 1e-3, False), (1 + 1e-3, True)):
        lim = value * factor
        m = motor(rated=BIG, peak=lim if name == "motor_peak1" else BIG, speed=BIG)
        d = linear(lead=lead, eta=eta, rated=lim if name == "drive_rated_force1" else BIG,
                   peak=lim if name == "drive_peak_force1" else BIG,
                   speed=lim if moving else BIG)
        g, ok, res = _result(stack, catalogs([m], [], [d], od=(OD,), wall=(WALL,)))
        if not moving:
            assert g[name] == pytest.approx(1 / factor - 1, rel=1e-6)
        assert ok is feasible and res.feasible is feasible


def test_pareto_front_is_feasible_and_nondominated(scara_stack, cat):
    settings = SelectionSettings(objectives="mass,energy", population=40, generations=25)
    res = select_drivetrain(scara_stack, cat, PAYLOAD, np.random.default_rng(5), settings)
    assert res.pareto and res.best == res.pareto[0]
    pr = design_problem(scara_stack, cat, PAYLOAD, settings)
    X = np.array([d.genome for d in res.pareto])
    e = pr.evaluate(X)
    assert e.feasible.all()
    for d in res.pareto:
        ref, energy = reference_constraints(scara_stack, pr, np.array(d.genome))
        assert max(ref.values()) <= 1e-12 and d.energy_j == pytest.approx(energy, rel=1e-9)
    F = np.array([[d.mass_kg, d.energy_j] for d in res.pareto])
    for f in F:
        assert not np.any(np.all(F <= f, axis=1) & np.any(F < f, axis=1))


def test_same_seed_same_result(scara_stack, cat):
    settings = SelectionSettings(population=30, generations=15)
    runs = [select_drivetrain(scara_stack, cat, PAYLOAD, np.random.default_rng(s), settings)
            for s in (11, 11, 12)]
    assert runs[0].closest == runs[1].closest and runs[0].n_evaluations == runs[1].n_evaluations
    assert runs[0].history == runs[1].history
    assert runs[0].history != runs[2].history
