"""The exported URDF's bodies against synth's (independent references: Coal on the collision
geometry of Pinocchio's GeometryModel, MuJoCo's model of the same file).

For every checked pair, Coal's distance between the URDF collision parts of the two bodies
(a capsule is a cylinder and two spheres: the minimum over the parts) equals synth's exact
clearance within 1e-6 m, on random chains (R and P joints, random MDH parameters) and on the
stored designs of the example tasks; there, Coal also finds every reported design clear of
the safety distance on every sample of its trajectory. A link capsule that runs to a prismatic
joint's moving carriage changes length with q and is rigid URDF geometry only as it is at
q = 0 (`DesignBody.rigid`): at other configurations its Coal capsule is built per
configuration between its two end points placed by Pinocchio's frames of the URDF links that
carry them (`UrdfBodies.stretched`), so every checked pair has an independent reference.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from chains import random_chain
from test_bodies_coal import (TOL, _random_environment, capsule, coal_distance,
                              obstacle_geometry)
from test_urdf import _result
from synth_cli.bodies import (BodySettings, Environment, InstallationSpace, RobotBodies,
                              SpaceKind, StoredSettings, design_bodies, frames_at,
                              stored_settings)
from synth_cli.chain import rot_rpy
from synth_cli.bodies.design import carried_bodies
from synth_cli.export.bodies import robot_parts
from synth_cli.export.urdf import joint_limits_of, to_urdf
from synth_cli.results import ResultsReader, Status
from synth_cli.symbolic import build_model
from synth_cli.symbolic.inertia import barycentric_to_delta

coal = pytest.importorskip("coal")
pin = pytest.importorskip("pinocchio")
mujoco = pytest.importorskip("mujoco")

SETTINGS = BodySettings(link_radius_m=0.025, tool_radius_m=0.012, payload_radius_m=0.04,
                        drive_radius_m=0.03, drive_length_m=0.08)


class UrdfBodies:
    """Pinocchio's model and collision GeometryModel of a URDF written by `to_urdf`, its
    objects grouped by synth body (Pinocchio names them <link>_<k> in document order)."""

    def __init__(self, text: str, parts):
        self.model = pin.buildModelFromXML(text)
        self.data = self.model.createData()
        self.geom = pin.buildGeomFromUrdfString(self.model, text, pin.GeometryType.COLLISION)
        self.gdata = self.geom.createData()
        count: dict[int, int] = {}
        owner = {}
        for p in parts:
            k = count.get(p.link, 0)
            count[p.link] = k + 1
            owner[f"{'base_link' if p.link == 0 else f'link{p.link}'}_{k}"] = p.body
        self.owner = [owner[o.name] for o in self.geom.geometryObjects]

    def at(self, q, stretched=()) -> dict[str, list]:
        """body name -> [(coal geometry, Transform3s)] of its parts at joint positions q; the
        bodies in `stretched` (synth `Body`, radius) as one capsule per configuration
        (`stretched`)."""
        pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata, q)
        out: dict[str, list] = {}
        for name, obj, m in zip(self.owner, self.geom.geometryObjects, self.gdata.oMg):
            out.setdefault(name, []).append(
                (obj.geometry, coal.Transform3s(m.rotation.copy(), m.translation.copy())))
        for body, radius in stretched:
            out[body.name] = [self.stretched(body, radius, q)]
        return out

    def stretched(self, body, radius, q):
        """(Coal capsule, Transform3s) of synth body `body` at q: between its end points
        point_a of frame_a and point_b of frame_b, each placed by Pinocchio's forward
        kinematics of the URDF link of that frame (base_link, link<i>, ee)."""
        n = self.model.nq
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        ends = []
        for frame, point in ((body.frame_a, body.point_a), (body.frame_b, body.point_b)):
            name = "base_link" if frame == 0 else "ee" if frame == n + 1 else f"link{frame}"
            m = self.data.oMf[self.model.getFrameId(name)]
            ends.append(m.rotation @ np.asarray(point, float) + m.translation)
        return capsule(ends[0], ends[1], radius)


def coal_min(parts, other) -> float:
    return min(coal_distance(g1, t1, g2, t2) for g1, t1 in parts for g2, t2 in other)


def _axis(parts):
    """(a, b, radius) of a body's capsule from its Coal parts: a Coal capsule, or the centres
    of its end spheres (a sphere alone: a == b)."""
    for g, t in parts:
        if isinstance(g, coal.Capsule):
            z = t.getRotation()[:, 2] * g.halfLength
            return t.getTranslation() - z, t.getTranslation() + z, g.radius
    balls = [(t.getTranslation(), g.radius) for g, t in parts if isinstance(g, coal.Sphere)]
    return balls[0][0], balls[-1][0], balls[0][1]


def space_reference(parts, space) -> float:
    """The clearance of a body (its Coal parts) to the boundary of the installation space it
    should lie in, independently of synth's code: a box by Coal's distance to its six outer
    half-spaces (min over the parts: their union is the capsule); the vertical cylinder's top
    and bottom by Coal half-spaces, its wall by 2001 points on the capsule's axis."""
    if space.kind is SpaceKind.BOX:
        rot = rot_rpy(0.0, 0.0, space.yaw_rad)
        c, h = np.asarray(space.position_m, float), np.asarray(space.size_m, float) / 2
        out = []
        for axis in range(3):
            for sign in (1.0, -1.0):
                n = sign * rot[:, axis]
                hs = coal.Halfspace(-n, -(float(n @ c) + h[axis]))  # solid beyond the face
                out += [coal_distance(g, t, hs, coal.Transform3s()) for g, t in parts]
        return min(out)
    lo, hi = space.z_range_m
    caps = [coal.Halfspace(np.array([0.0, 0.0, -1.0]), -hi),
            coal.Halfspace(np.array([0.0, 0.0, 1.0]), lo)]
    ends = min(coal_distance(g, t, hs, coal.Transform3s()) for hs in caps for g, t in parts)
    a, b, r = _axis(parts)
    pts = a + np.linspace(0.0, 1.0, 2001)[:, None] * (b - a)
    wall = space.radius_m - np.hypot(pts[:, 0] - space.position_m[0],
                                     pts[:, 1] - space.position_m[1]).max() - r
    return min(ends, wall)


def compare(urdf: UrdfBodies, cl, q, env, safety=None, stretched=()) -> dict:
    """Coal against synth's clearances `cl` (S, K) at q (S, n) (the installation space:
    `space_reference`, its wall sampled: within 1e-6 m). The bodies `stretched` ((Body,
    radius), not rigid on a link) are capsules built per configuration. With `safety`, also
    Coal's distance >= safety - TOL for every compared pair and sample."""
    obstacles = {f"obstacle {ob.name}": [obstacle_geometry(ob)] for ob in env.obstacles}
    if env.floor_z_m is not None:
        obstacles["floor"] = [(coal.Halfspace(np.array([0.0, 0.0, 1.0]), env.floor_z_m),
                               coal.Transform3s())]
    worst, count = 0.0, 0
    for s in range(q.shape[0]):
        parts = urdf.at(q[s], stretched)
        for k, (body, other) in enumerate(cl.labels):
            if other == "installation space":
                ref = space_reference(parts[body], env.space)
            else:
                ref = coal_min(parts[body], parts[other] if other in parts
                               else obstacles[other])
            mine = float(cl.values[s, k])
            if ref > TOL or other in ("floor", "installation space"):
                assert mine == pytest.approx(ref, abs=TOL), (body, other, s, mine, ref)
                worst = max(worst, abs(mine - ref))
            else:  # touching or penetrating: the same verdict
                assert mine < TOL, (body, other, s, mine, ref)
            if safety is not None:
                assert ref >= safety - TOL, (body, other, s, ref)
            count += 1
    return {"worst": worst, "count": count}


def _random_case(seed):
    rng = np.random.default_rng(500 + seed)
    chain, rho = random_chain(rng)
    ball = barycentric_to_delta(1.0, np.zeros(3), 0.01 * np.eye(3))  # MuJoCo-valid inertia
    result = _result(chain, rho, np.tile(ball, chain.n), np.zeros(chain.n))
    stored = StoredSettings(SETTINGS, tuple(rng.uniform(-0.1, 0.1, 3)),
                            _random_environment(rng))
    return rng, chain, rho, result, stored


@pytest.mark.parametrize("seed", range(8))
def test_bodies_are_rigid_on_the_link_that_carries_them(seed):
    """Every body's ends, constant in its link's frame, are where synth puts them at any q
    (also across prismatic joints: no body changes length with q)."""
    rng, chain, rho, _, stored = _random_case(seed)
    robot = RobotBodies(chain, stored.settings, stored.payload_com_m)
    q = rng.uniform(-1.5, 1.5, (6, chain.n))
    frames, t_ee = frames_at(build_model(chain), q, rho)
    a, b = robot.endpoints(frames, t_ee)
    carried = carried_bodies(robot, rho)
    prismatic = [j.type.value == "P" for j in chain.joints] + [False]
    for body, rb in zip(carried, robot.bodies):  # not rigid: exactly the capsules to a carriage
        assert body.rigid == (not (rb.kind.value == "link" and rb.frame_b <= chain.n
                                   and prismatic[rb.frame_b - 1])), body.name
    for k, body in enumerate(carried):
        if not body.rigid:
            continue
        f = frames[:, body.link]
        for end, want in ((body.a, a[:, k]), (body.b, b[:, k])):
            got = np.einsum("sij,j->si", f[:, :3, :3], end) + f[:, :3, 3]
            np.testing.assert_allclose(got, want, atol=1e-12, err_msg=body.name)


@pytest.mark.parametrize("seed", range(8))
def test_urdf_collision_geometry_has_synth_distances(seed):
    rng, chain, rho, result, stored = _random_case(seed)
    parts = robot_parts(result, stored)
    urdf = UrdfBodies(to_urdf(result, stored=stored), parts)
    bodies = design_bodies(result, stored)
    assert sorted(set(urdf.owner)) == sorted(b.name for b in bodies.bodies)
    root = ET.fromstring(to_urdf(result, stored=stored))  # every material is defined
    defined = {m.get("name") for m in root.findall("material")}
    assert {m.get("name") for m in root.iter("material")} == defined
    assert len(urdf.owner) == sum(3 if b.length_m > 1e-9 else 1 for b in bodies.bodies)
    q = rng.uniform(-1.5, 1.5, (6, chain.n))
    cl = bodies.clearances(q)
    assert any(o in bodies.robot.names for _, o in cl.labels), "self-collision pairs"
    got = compare(urdf, cl, q, stored.environment, stretched=stretched_bodies(bodies))
    assert got["count"] >= 6 * len(cl)
    # with every prismatic joint at 0 the capsules to a carriage are rigid geometry too
    q[:, [j.type.value == "P" for j in chain.joints]] = 0.0
    got = compare(urdf, bodies.clearances(q), q, stored.environment)
    assert got["count"] >= 6 * len(cl)


def stretched_bodies(bodies) -> tuple:
    """(synth Body, radius) of the design's checked bodies that are not rigid on a link."""
    loose = {b.name for b in bodies.checked if not b.rigid}
    return tuple((body, r) for body, r in zip(bodies.robot.bodies, bodies.radii)
                 if body.name in loose)


def test_stretched_capsules_are_covered():
    """Some random chains have capsules to a prismatic carriage, and their pairs are compared
    against the per-configuration Coal capsule away from q = 0 (where the URDF's would be
    wrong)."""
    seen = 0
    for seed in range(8):
        rng, chain, rho, result, stored = _random_case(seed)
        bodies = design_bodies(result, stored)
        stretched = stretched_bodies(bodies)
        if not stretched:
            continue
        urdf = UrdfBodies(to_urdf(result, stored=stored), robot_parts(result, stored))
        q = rng.uniform(-1.5, 1.5, (3, chain.n))
        cl = bodies.clearances(q)
        names = {b.name for b, _ in stretched}
        sub = [k for k, (b, o) in enumerate(cl.labels) if b in names or o in names]
        assert sub
        part = type(cl)(tuple(cl.labels[k] for k in sub), cl.values[:, sub])
        got = compare(urdf, part, q, stored.environment, stretched=stretched)
        assert got["count"] == 3 * len(sub)
        with pytest.raises(AssertionError):  # the URDF's q = 0 geometry is not the reference
            compare(urdf, part, q, stored.environment)
        seen += 1
    assert seen >= 2


def test_pinocchio_compute_distances_agrees():
    """Pinocchio's own pipeline (GeometryModel collision pairs, computeDistances) gives the
    same distances as Coal on the placed geometries."""
    rng, chain, rho, result, stored = _random_case(1)
    urdf = UrdfBodies(to_urdf(result, stored=stored), robot_parts(result, stored))
    bodies = design_bodies(result, stored)
    index = {name: [k for k, o in enumerate(urdf.owner) if o == name] for name in urdf.owner}
    names = bodies.robot.names
    rigid = {b.name for b in bodies.bodies if b.rigid}
    pairs = [(names[i], names[k]) for i, k in bodies.robot.self_pairs
             if names[i] in rigid and names[k] in rigid]
    for b, o in pairs:
        for i in index[b]:
            for k in index[o]:
                urdf.geom.addCollisionPair(pin.CollisionPair(i, k))
    gdata = urdf.geom.createData()
    for req in gdata.distanceRequests:
        req.gjk_tolerance = 1e-10
    q = rng.uniform(-1.5, 1.5, chain.n)
    pin.computeDistances(urdf.model, urdf.data, urdf.geom, gdata, q)
    cl = bodies.clearances(q[None])
    col = {label: k for k, label in enumerate(cl.labels)}
    best: dict = {}
    for cp, res in zip(urdf.geom.collisionPairs, gdata.distanceResults):
        key = (urdf.owner[cp.first], urdf.owner[cp.second])
        best[key] = min(best.get(key, np.inf), res.min_distance)
    assert best
    for key, ref in best.items():
        mine = cl.values[0, col[key]]
        if ref > TOL:
            assert mine == pytest.approx(ref, abs=TOL), key
        else:
            assert mine < TOL, key


def _mujoco_geoms(text):
    model = mujoco.MjModel.from_xml_string(text)
    data = mujoco.MjData(model)
    return model, data


@pytest.mark.parametrize("seed", range(4))
def test_mujoco_sees_the_same_parts(seed):
    """MuJoCo loads the URDF with one geom per collision part: the same kinds, sizes and, at
    random q, the same world positions as Pinocchio's."""
    rng, chain, rho, result, stored = _random_case(seed)
    parts = robot_parts(result, stored)
    text = to_urdf(result, stored=stored)
    urdf = UrdfBodies(text, parts)
    model, data = _mujoco_geoms(text)
    assert model.ngeom == len(parts) == urdf.geom.ngeoms
    q = rng.uniform(-1.5, 1.5, chain.n)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    pin.updateGeometryPlacements(urdf.model, urdf.data, urdf.geom, urdf.gdata, q)

    def key(kind, size, pos):
        return (kind, *np.round(size, 9), *np.round(pos, 7))
    mine = sorted(key("sphere" if t == mujoco.mjtGeom.mjGEOM_SPHERE else "cylinder",
                      size[:1] if t == mujoco.mjtGeom.mjGEOM_SPHERE else size[:2], pos)
                  for t, size, pos in zip(model.geom_type, model.geom_size, data.geom_xpos))
    ref = sorted(key("sphere", [o.geometry.radius], m.translation)
                 if isinstance(o.geometry, coal.Sphere) else
                 key("cylinder", [o.geometry.radius, o.geometry.halfLength], m.translation)
                 for o, m in zip(urdf.geom.geometryObjects, urdf.gdata.oMg))
    assert mine == ref


# -- the example tasks' stored designs ------------------------------------------------------
def check_reported_designs(path, stride: int = 1) -> dict:
    """Every ok structure of a results file: synth's clearances of the stored design equal the
    stored minima; Coal on the URDF's collision parts equals them on every `stride`-th sample
    and clears the safety distance."""
    reader = ResultsReader(path)
    stored = stored_settings(reader)
    task = json.loads(reader.task_text)
    safety = stored.environment.safety_distance_m
    ok = [n for n, st, _ in reader.ranking if st == Status.OK.value]
    assert ok, f"{path}: no ok structure"
    worst, count, pairs, space = 0.0, 0, 0, 0
    for name in ok:
        s = reader.structure(name)
        bodies = design_bodies(s, reader)
        cl = bodies.clearances(s.q)
        assert cl.labels == s.clearance_pairs, name
        np.testing.assert_allclose(cl.minimum(), s.clearance_min_m, atol=1e-9, err_msg=name)
        assert (cl.values >= safety - 1e-6).all(), name
        text = to_urdf(s, joint_limits_of(s, task), reader)
        urdf = UrdfBodies(text, robot_parts(s, reader))
        idx = np.arange(0, len(s.q), stride)
        sub = type(cl)(cl.labels, cl.values[idx])
        got = compare(urdf, sub, s.q[idx], stored.environment, safety,
                      stretched=stretched_bodies(bodies))
        worst, count, pairs = max(worst, got["worst"]), count + got["count"], pairs + len(cl)
        space += sum(o == "installation space" for _, o in cl.labels)
    return {"structures": len(ok), "worst": worst, "count": count, "pairs": pairs,
            "space": space}


@pytest.mark.parametrize("task", ["planar_pick_place", "scara_pick_place"])
def test_reported_designs_are_clear_in_coal(example_results, task):
    got = check_reported_designs(example_results(task))
    assert got["pairs"] > 0, got


@pytest.fixture(scope="module")
def cell_results(tmp_path_factory):
    from example_runs import run_example
    return run_example("scara_cell", tmp_path_factory.mktemp("cell"), "S4RRPR1,S4PRRR1")


def test_reported_designs_in_the_cell_are_clear_in_coal(cell_results):
    """The 3T1R cell (obstacle, table floor, installation space): a sample of structures."""
    got = check_reported_designs(cell_results)
    assert got["pairs"] > 0, got
    assert got["space"] > 0, got  # the vertical cylinder, against an independent reference


@pytest.mark.parametrize("space", [
    InstallationSpace(SpaceKind.BOX, (0.15, 0.05, 0.3), (1.3, 1.1, 0.8), yaw_rad=0.3),
    InstallationSpace(SpaceKind.CYLINDER, (0.1, -0.05, 0.0), radius_m=0.72,
                      z_range_m=(-1.0, 2.0))])  # tall: its wall is what binds
def test_other_spaces_around_the_cell_designs_equal_coal(cell_results, space):
    """The cell's stored designs against installation spaces that are not the task's (its
    own binds at the top and bottom): a yawed box, where synth's clearance to the boundary
    equals Coal's distance to the six outer half-spaces, and a vertical cylinder whose wall
    binds (2001 sampled axis points)."""
    reader = ResultsReader(cell_results)
    stored = stored_settings(reader)
    env = Environment(space=space, safety_distance_m=stored.environment.safety_distance_m)
    count = inside = 0
    for name in [n for n, st, _ in reader.ranking if st == Status.OK.value]:
        s = reader.structure(name)
        bodies = design_bodies(s, reader)
        idx = np.arange(0, len(s.q), 25)
        cl = bodies.clearances(s.q[idx], env)
        cols = [k for k, (_, o) in enumerate(cl.labels) if o == "installation space"]
        cl = type(cl)(tuple(cl.labels[k] for k in cols), cl.values[:, cols])
        urdf = UrdfBodies(to_urdf(s, None, reader), robot_parts(s, reader))
        got = compare(urdf, cl, s.q[idx], env, stretched=stretched_bodies(bodies))
        count += got["count"]
        inside += int((cl.values > TOL).sum())
    assert count and inside > count // 2, (count, inside)


@pytest.mark.slow
@pytest.mark.parametrize("task,structures", [
    ("scara_cell", None),
    ("handling_3t3r_floor", "S6RRRRRR5,S6RRRRRR6")])
def test_every_reported_design_is_clear_in_coal(tmp_path, monkeypatch, task, structures):
    import example_runs
    if task.startswith("handling"):
        monkeypatch.setitem(example_runs.SMALL, "solver", {"starts": 8, "candidates": 1,
                                                           "keypoints": 10, "max_iter": 150})
    got = check_reported_designs(example_runs.run_example(task, tmp_path, structures))
    assert got["pairs"] > 0, got
