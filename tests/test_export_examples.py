"""Exported robots of the example tasks: Pinocchio's forward kinematics of the URDF puts the
tool frame on the trajectory (all three coordinates and the orientation, every sample), and
MuJoCo loads each URDF unmodified and its inverse dynamics (with synth's reflected rotor
inertia as joint armature) reproduces the stored joint torques."""

from __future__ import annotations

import json

import numpy as np
import pytest

from synth_cli.export.urdf import joint_limits_of, read_armature, to_urdf
from synth_cli.results import ResultsReader, Status

pin = pytest.importorskip("pinocchio")
mujoco = pytest.importorskip("mujoco")

TASKS = ["planar_pick_place", "scara_pick_place"]


def _robots(path):
    r = ResultsReader(path)
    ok = [n for n, st, _ in r.ranking if st == Status.OK.value]
    assert ok, f"{path}: no ok structure to test"
    task = json.loads(r.task_text)
    for name in ok:
        s = r.structure(name)
        yield r, s, to_urdf(s, joint_limits_of(s, task))


def check_tool_frame_on_the_trajectory(path):
    for r, s, text in _robots(path):
        model = pin.buildModelFromXML(text)
        data = model.createData()
        fid = model.getFrameId("ee")
        pos, rot = [], []
        for q in s.q:
            pin.framesForwardKinematics(model, data, q)
            pos.append(data.oMf[fid].translation.copy())
            rot.append(data.oMf[fid].rotation.copy())
        np.testing.assert_allclose(np.array(pos), r.trajectory["position"], atol=1e-8,
                                   err_msg=s.name)
        np.testing.assert_allclose(np.array(rot), r.trajectory["rotation"], atol=1e-8,
                                   err_msg=s.name)


def check_geometry(path):
    """Pinocchio's collision and visual models of the URDF: one cylinder per tube (its ends at
    O_i and O_{i+1}, the end-effector origin for the last link) and two per joint (motor and
    transmission, centred on the joint origin, along the joint axis), with the stored sizes;
    positions at q = 0 as in the inertia model."""
    for r, s, text in _robots(path):
        model = pin.buildModelFromXML(text)
        data = model.createData()
        n = model.nq
        tubes = np.flatnonzero(np.isfinite(s.tubes["outer_diameter_m"]))
        for kind in (pin.GeometryType.COLLISION, pin.GeometryType.VISUAL):
            geom = pin.buildGeomFromUrdfString(model, text, kind)
            assert geom.ngeoms == len(tubes) + 2 * n, s.name
            q = np.zeros(n)   # bodies are placed at q = 0 (a prismatic joint's far end moves)
            pin.framesForwardKinematics(model, data, q)
            gdata = geom.createData()
            pin.updateGeometryPlacements(model, data, geom, gdata, q)
            ends = [data.oMi[j].translation for j in range(1, n + 1)]
            ends.append(data.oMf[model.getFrameId("ee")].translation)
            by_link = {}
            for obj, place in zip(geom.geometryObjects, gdata.oMg):
                by_link.setdefault(obj.parentJoint, []).append((obj.geometry, place))
            for i in range(n):
                # body i: the tube of link i (if any, written first), joint i+1's drive
                bodies = by_link[i][1:] if i - 1 in tubes else by_link[i]
                axis = (data.oMi[i + 1].rotation[:, 2])
                for part, (cyl, place) in zip(("motor", "transmission"), bodies[:2]):
                    assert cyl.radius == pytest.approx(s.drives[f"{part}_diameter_m"][i] / 2)
                    assert 2 * cyl.halfLength == pytest.approx(s.drives[f"{part}_length_m"][i])
                    np.testing.assert_allclose(place.translation, ends[i], atol=1e-9)
                    assert abs(place.rotation[:, 2] @ axis) == pytest.approx(1.0)
            for i in tubes:
                cyl, place = by_link[i + 1][0]
                half = cyl.halfLength * place.rotation[:, 2]
                got = sorted([tuple(place.translation - half), tuple(place.translation + half)])
                want = sorted([tuple(ends[i]), tuple(ends[i + 1])])
                np.testing.assert_allclose(got, want, atol=1e-9, err_msg=s.name)
                assert cyl.radius == pytest.approx(s.tubes["outer_diameter_m"][i] / 2)


def check_mujoco_inverse_dynamics(path, n_samples=9):
    for r, s, text in _robots(path):
        model = mujoco.MjModel.from_xml_string(text)          # the file as written
        assert model.njnt == s.q.shape[1] and model.nv == s.q.shape[1]
        arm = read_armature(text)
        for j in range(model.njnt):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
            model.dof_armature[model.jnt_dofadr[j]] = arm[name]
        assert not model.dof_damping.any() and not model.dof_frictionloss.any()
        model.opt.gravity[:] = r.gravity
        # no contacts between the collision cylinders, no joint-limit forces
        model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
        data = mujoco.MjData(model)
        scale = np.abs(s.tau).max()
        for k in np.linspace(0, len(s.q) - 1, n_samples).astype(int):
            data.qpos[:], data.qvel[:], data.qacc[:] = s.q[k], s.qd[k], s.qdd[k]
            mujoco.mj_inverse(model, data)
            np.testing.assert_allclose(data.qfrc_inverse, s.tau[k], rtol=0,
                                       atol=1e-9 * scale, err_msg=s.name)


@pytest.mark.parametrize("task", TASKS)
def test_tool_frame_on_the_trajectory(example_results, task):
    check_tool_frame_on_the_trajectory(example_results(task))


@pytest.mark.parametrize("task", TASKS)
def test_urdf_geometry_is_the_stored_tubes_and_housings(example_results, task):
    check_geometry(example_results(task))


@pytest.mark.parametrize("task", TASKS)
def test_mujoco_loads_the_urdf_and_reproduces_the_torques(example_results, task):
    check_mujoco_inverse_dynamics(example_results(task))


@pytest.mark.slow
@pytest.mark.parametrize("task,structures,solver", [
    ("scara_pick_place", None, None),                        # all 35 structures
    # 3T3R: a sample (all 326 take hours); these two are feasible with 8 starts
    ("handling_3t3r", "S6RRRRRR5,S6RRRRRR6", {"starts": 8, "candidates": 1, "keypoints": 10,
                                              "max_iter": 150})])
def test_every_structure_of_the_examples_exports_right(tmp_path, monkeypatch, task,
                                                       structures, solver):
    import example_runs
    from test_results_parts import test_stored_parts_rebuild_the_stored_delta_and_mass as parts

    if solver:
        monkeypatch.setitem(example_runs.SMALL, "solver", solver)
    path = example_runs.run_example(task, tmp_path, structures)
    check_tool_frame_on_the_trajectory(path)
    check_geometry(path)
    check_mujoco_inverse_dynamics(path)
    parts(lambda _: path, task)
