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
        yield r, s, to_urdf(s, joint_limits_of(s, task), r)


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


def _by_body(model, geom, parts):
    """Pinocchio's objects (named <link>_<k> in document order) -> the `to_urdf` parts."""
    count, named = {}, {}
    for p in parts:
        k = count.get(p.link, 0)
        count[p.link] = k + 1
        named[f"{'base_link' if p.link == 0 else f'link{p.link}'}_{k}"] = p
    return [named[o.name] for o in geom.geometryObjects]


def check_geometry(path):
    """Pinocchio's collision and visual models of the URDF: per body of
    `synth_cli.bodies.design_bodies` its parts (a capsule: a cylinder and two end spheres of
    its radius; a housing: a cylinder) with the stored sizes, where the bodies are at q = 0.
    Link i's capsule runs from O_i to O_{i+1} (the end-effector origin for the last link),
    with the tube's outer radius; the motor and the transmission of joint j are centred on
    O_j along the joint axis."""
    from synth_cli.export.bodies import robot_parts

    for r, s, text in _robots(path):
        model = pin.buildModelFromXML(text)
        data = model.createData()
        n = model.nq
        parts = robot_parts(s, r)
        q = np.zeros(n)
        pin.framesForwardKinematics(model, data, q)
        frames = [data.oMf[model.getFrameId("base_link")].homogeneous] + \
            [data.oMi[j].homogeneous for j in range(1, n + 1)]
        ends = [f[:3, 3] for f in frames[1:]] + [data.oMf[model.getFrameId("ee")].translation]
        for kind in (pin.GeometryType.COLLISION, pin.GeometryType.VISUAL):
            geom = pin.buildGeomFromUrdfString(model, text, kind)
            assert geom.ngeoms == len(parts), s.name
            gdata = geom.createData()
            pin.updateGeometryPlacements(model, data, geom, gdata, q)
            placed = {}
            for part, obj, place in zip(_by_body(model, geom, parts), geom.geometryObjects,
                                        gdata.oMg):
                g = obj.geometry
                assert g.radius == pytest.approx(part.radius_m, rel=1e-12), part.name
                if part.shape == "cylinder":
                    assert 2 * g.halfLength == pytest.approx(part.length_m, rel=1e-12)
                placed[part.name] = (g, place)
            for i in range(n + 1):  # link capsules
                if f"link{i}" not in placed:
                    continue
                for end, want in (("a", frames[i][:3, 3]), ("b", ends[i])):
                    if f"link{i}_{end}" in placed:
                        np.testing.assert_allclose(placed[f"link{i}_{end}"][1].translation,
                                                   want, atol=1e-9, err_msg=s.name)
                if 1 <= i and np.isfinite(s.tubes["outer_diameter_m"][i - 1]):
                    assert placed[f"link{i}"][0].radius == pytest.approx(
                        s.tubes["outer_diameter_m"][i - 1] / 2)
            for j in range(1, n + 1):  # housings
                axis = frames[j][:3, 2]
                for part in ("motor", "transmission"):
                    cyl, place = placed[f"drive{j}_{part}"]
                    assert cyl.radius == pytest.approx(s.drives[f"{part}_diameter_m"][j - 1] / 2)
                    assert 2 * cyl.halfLength == pytest.approx(
                        s.drives[f"{part}_length_m"][j - 1])
                    np.testing.assert_allclose(place.translation, frames[j][:3, 3], atol=1e-9)
                    assert abs(place.rotation[:, 2] @ axis) == pytest.approx(1.0)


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
def test_urdf_geometry_is_the_stored_bodies_and_housings(example_results, task):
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
