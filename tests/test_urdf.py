"""URDF export: Pinocchio's torques from the URDF equal synth's (plus the reflected rotor inertia)."""

from __future__ import annotations

import numpy as np
import pytest

from chains import random_chain, random_delta, random_gravity, random_state
from synth_cli.chain import MDH_KEYS
from synth_cli.export.urdf import read_armature, to_urdf
from synth_cli.results import Status, StructureResult
from synth_cli.robots import reference_chain, reference_delta
from synth_cli.symbolic import build_model

pin = pytest.importorskip("pinocchio")


def _result(chain, rho, delta, armature):
    model = build_model(chain)
    frames, _ = model.fk(np.zeros(chain.n), rho)
    base = np.array(frames)[:, :4]
    t_n = np.array(frames)[:, -4:]
    ee = np.linalg.solve(t_n, np.array(model.fk(np.zeros(chain.n), rho)[1]))
    joints = [{"type": j.type.value, **{k: getattr(j, k) for k in MDH_KEYS}}
              for j in chain.joints]
    return StructureResult(name=chain.name, status=Status.OK, structure={"joints": joints},
                           rho=np.asarray(rho), rho_names=chain.params, base=base, ee=ee,
                           delta=delta, rotor_inertia_kgm2=armature)


@pytest.mark.parametrize("case", ["scara", "industrial", 0, 1, 2])
def test_urdf_dynamics_match(case):
    rng = np.random.default_rng(7)
    if isinstance(case, int):
        chain, rho = random_chain(np.random.default_rng(case), name=f"rand{case}")
        delta = random_delta(rng, chain.n)
    else:
        chain = reference_chain(case)
        rho, delta = np.array(chain.rho_vector()), reference_delta(case)
    armature = rng.uniform(0.0, 0.5, chain.n)
    text = to_urdf(_result(chain, rho, delta, armature))
    pm = pin.buildModelFromXML(text)
    arm = read_armature(text)
    pm.armature[:] = [arm[f"joint{i + 1}"] for i in range(chain.n)]
    g = random_gravity(rng)
    pm.gravity = pin.Motion(g, np.zeros(3))
    model = build_model(chain)
    data = pm.createData()
    for _ in range(3):
        q, qd, qdd = random_state(rng, chain.n)
        ours = np.array(model.invdyn(q, qd, qdd, rho, g, delta)).ravel() + armature * qdd
        ref = pin.rnea(pm, data, q, qd, qdd)
        np.testing.assert_allclose(ref, ours, atol=1e-9 * max(1, np.abs(ours).max()))
    # the end-effector link sits where synth's forward kinematics puts it
    fid = pm.getFrameId("ee")
    q = rng.uniform(-1, 1, chain.n)
    pin.framesForwardKinematics(pm, data, q)
    np.testing.assert_allclose(data.oMf[fid].homogeneous, np.array(model.fk(q, rho)[1]),
                               atol=1e-12)
