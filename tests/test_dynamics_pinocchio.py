"""Inverse dynamics, regressors and joint wrenches against Pinocchio (relative error <= 1e-9)."""

from __future__ import annotations

import numpy as np
import pytest

from chains import random_chain, random_delta, random_gravity, random_state
from synth_cli.pinocchio_model import pinocchio_model
from synth_cli.robots import REFERENCE_ROBOTS, reference_chain, reference_delta
from synth_cli.symbolic import build_model, identify_base_parameters
from synth_cli.symbolic.baseparams import base_regressor_function

pin = pytest.importorskip("pinocchio")

TOL = 1e-9


def rel_err(a, b) -> float:
    a, b = np.asarray(a, float).ravel(), np.asarray(b, float).ravel()
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


def _cases():
    for name in REFERENCE_ROBOTS:
        yield pytest.param(name, id=name)
    for seed in range(12):
        yield pytest.param(seed, id=f"random{seed}")


def _setup(case):
    rng = np.random.default_rng(1000 + (case if isinstance(case, int) else 0))
    if isinstance(case, int):
        chain, rho = random_chain(rng, name=f"rand{case}")
        delta = random_delta(rng, chain.n)
    else:
        chain = reference_chain(case)
        rho = np.array(chain.rho_vector())
        delta = reference_delta(case)
    return rng, chain, rho, delta


@pytest.mark.parametrize("case", list(_cases()))
def test_dynamics_match_pinocchio(case):
    rng, chain, rho, delta = _setup(case)
    model = build_model(chain)
    phi_w = model.wrench_regressor
    for _ in range(4):
        g = random_gravity(rng)
        pm, _ = pinocchio_model(chain, rho, delta, g)
        data = pm.createData()
        q, qd, qdd = random_state(rng, chain.n)
        tau_ref = pin.rnea(pm, data, q, qd, qdd)
        tau = np.array(model.invdyn(q, qd, qdd, rho, g, delta)).ravel()
        assert rel_err(tau, tau_ref) <= TOL
        phi = np.array(model.regressor(q, qd, qdd, rho, g))
        assert rel_err(phi @ delta, tau_ref) <= TOL
        w_ref = np.concatenate([np.r_[data.f[i + 1].linear, data.f[i + 1].angular]
                                for i in range(chain.n)])
        assert rel_err(np.array(model.wrench(q, qd, qdd, rho, g, delta)).ravel(), w_ref) <= TOL
        assert rel_err(np.array(phi_w(q, qd, qdd, rho, g)) @ delta, w_ref) <= TOL


@pytest.mark.parametrize("case", list(_cases()))
def test_regressor_columns_match_pinocchio_regressor(case):
    """Column by column against pin.computeJointTorqueRegressor (same parameters, reordered)."""
    rng, chain, rho, _ = _setup(case)
    model = build_model(chain)
    g = random_gravity(rng)
    pm, _ = pinocchio_model(chain, rho, None, g)
    q, qd, qdd = random_state(rng, chain.n)
    ref = pin.computeJointTorqueRegressor(pm, pm.createData(), q, qd, qdd)
    # pinocchio per body: m, mc_x, mc_y, mc_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz (about the frame origin)
    # synth: XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M
    order = [4, 5, 7, 6, 8, 9, 1, 2, 3, 0]
    perm = np.concatenate([10 * i + np.array(order) for i in range(chain.n)])
    phi = np.array(model.regressor(q, qd, qdd, rho, g))
    assert rel_err(phi, ref[:, perm]) <= TOL


@pytest.mark.parametrize("case", list(_cases()))
def test_base_regressor_matches_pinocchio(case):
    rng, chain, rho, delta = _setup(case)
    model = build_model(chain)
    base = identify_base_parameters(model, rho)
    f_beta = base_regressor_function(model, base)
    beta = base.beta(delta)
    for _ in range(3):
        g = random_gravity(rng)
        pm, _ = pinocchio_model(chain, rho, delta, g)
        q, qd, qdd = random_state(rng, chain.n)
        tau_ref = pin.rnea(pm, pm.createData(), q, qd, qdd)
        assert rel_err(np.array(f_beta(q, qd, qdd, rho, g)) @ beta, tau_ref) <= TOL


@pytest.mark.parametrize("case", list(_cases()))
def test_kinematics_match_pinocchio(case):
    rng, chain, rho, _ = _setup(case)
    model = build_model(chain)
    pm, frame = pinocchio_model(chain, rho)
    data = pm.createData()
    for _ in range(3):
        q, _, _ = random_state(rng, chain.n)
        pin.forwardKinematics(pm, data, q)
        pin.updateFramePlacements(pm, data)
        frames, t_ee = (np.array(x) for x in model.fk(q, rho))
        for i in range(chain.n):
            assert rel_err(frames[:, 4 * (i + 1):4 * (i + 2)], data.oMi[i + 1].homogeneous) <= TOL
        assert rel_err(t_ee, data.oMf[frame].homogeneous) <= TOL
        j_ref = pin.computeFrameJacobian(pm, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        assert rel_err(np.array(model.jacobian(q, rho)), j_ref) <= TOL
