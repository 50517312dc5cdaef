"""synth's body distances against Coal (independent reference) on random chains."""

from __future__ import annotations

import math

import numpy as np
import pytest

from synth_cli.bodies import (BodySettings, Environment, InstallationSpace, Obstacle,
                              RobotBodies, ShapeKind, SpaceKind, frames_at)
from synth_cli.bodies import distance
from synth_cli.chain import rot_rpy
from synth_cli.symbolic import build_model
from tests.chains import random_chain

coal = pytest.importorskip("coal")

TOL = 1e-6


def _frame_z(u):
    """A rotation whose z axis is u."""
    u = u / np.linalg.norm(u)
    helper = np.eye(3)[np.argmin(np.abs(u))]
    x = np.cross(helper, u)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(u, x), u])


def capsule(a, b, r):
    """(coal geometry, transform) of the capsule a-b (a sphere when a == b)."""
    length = float(np.linalg.norm(b - a))
    centre = (a + b) / 2
    if length < 1e-12:
        return coal.Sphere(r), coal.Transform3s(np.eye(3), centre)
    return coal.Capsule(r, length), coal.Transform3s(_frame_z(b - a), centre)


def coal_distance(g1, t1, g2, t2) -> float:
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    req.gjk_tolerance = 1e-10  # the default (1e-6) leaves GJK 2e-6 m off on cylinders
    coal.distance(g1, t1, g2, t2, req, res)
    return float(res.min_distance)


def obstacle_geometry(ob: Obstacle):
    t = coal.Transform3s(ob.rotation, ob.centre)
    if ob.kind is ShapeKind.BOX:
        return coal.Box(*ob.size_m), t
    if ob.kind is ShapeKind.CYLINDER:
        return coal.Cylinder(ob.size_m[0], ob.size_m[1]), t
    return coal.Sphere(ob.size_m[0]), t


def _random_environment(rng) -> Environment:
    obstacles = (
        Obstacle("box", ShapeKind.BOX, tuple(rng.uniform(0.05, 0.6, 3)),
                 tuple(rng.uniform(-0.8, 0.8, 3)), tuple(rng.uniform(-math.pi, math.pi, 3))),
        Obstacle("cyl", ShapeKind.CYLINDER, (rng.uniform(0.05, 0.3), rng.uniform(0.1, 0.8)),
                 tuple(rng.uniform(-0.8, 0.8, 3)), tuple(rng.uniform(-math.pi, math.pi, 3))),
        Obstacle("ball", ShapeKind.SPHERE, (rng.uniform(0.05, 0.3),),
                 tuple(rng.uniform(-0.8, 0.8, 3))))
    return Environment(obstacles, floor_z_m=float(rng.uniform(-1.0, 0.0)), space=None)


def _settings(rng) -> BodySettings:
    return BodySettings(link_radius_m=rng.uniform(0.01, 0.05), tool_radius_m=0.015,
                        payload_radius_m=0.04, drive_radius_m=0.03, drive_length_m=0.08)


@pytest.mark.parametrize("seed", range(6))
def test_body_distances_equal_coal(seed):
    rng = np.random.default_rng(100 + seed)
    chain, rho = random_chain(rng)
    bodies = RobotBodies(chain, _settings(rng), payload_com_m=rng.uniform(-0.1, 0.1, 3))
    env = _random_environment(rng)
    q = rng.uniform(-math.pi, math.pi, (8, chain.n))
    a, b = bodies.endpoints(*frames_at(build_model(chain), q, rho))
    cl = bodies.clearances(a, b, env)
    r = bodies.radii
    index = {body.name: i for i, body in enumerate(bodies.bodies)}
    obstacles = {f"obstacle {ob.name}": obstacle_geometry(ob) for ob in env.obstacles}
    floor = coal.Halfspace(np.array([0.0, 0.0, 1.0]), env.floor_z_m)
    checked = {"self": 0, "obstacle": 0, "floor": 0}
    for s in range(q.shape[0]):
        for k, (name, other) in enumerate(cl.labels):
            i = index[name]
            g1, t1 = capsule(a[s, i], b[s, i], r[i])
            if other in index:
                j = index[other]
                ref = coal_distance(g1, t1, *capsule(a[s, j], b[s, j], r[j]))
                kind = "self"
            elif other == "floor":
                ref = coal_distance(g1, t1, floor, coal.Transform3s())
                kind = "floor"
            else:
                ref = coal_distance(g1, t1, *obstacles[other])
                kind = "obstacle"
            mine = cl.values[s, k]
            if ref > 1e-6 or kind == "floor":
                assert mine == pytest.approx(ref, abs=TOL), (name, other, s)
                checked[kind] += 1
            else:  # touching or penetrating: the same verdict
                assert mine < 1e-6, (name, other, s, mine, ref)
    assert all(v > 0 for v in checked.values()), checked


def test_segment_segment_against_coal_many_pairs():
    """20,000 random segment pairs (the reference toolbox's endpoint shortcut fails 16 %)."""
    rng = np.random.default_rng(7)
    p = rng.uniform(-1, 1, (20000, 4, 3))
    p[::50, 3] = p[::50, 2] + 0.5 * (p[::50, 1] - p[::50, 0])  # parallel pairs
    p[1::97, 1] = p[1::97, 0]  # a point against a segment
    mine = distance.segment_segment(p[:, 0], p[:, 1], p[:, 2], p[:, 3])
    r = 0.01
    for k in range(0, 20000, 7):
        ref = coal_distance(*capsule(p[k, 0], p[k, 1], r), *capsule(p[k, 2], p[k, 3], r))
        if ref > 1e-6:
            assert mine[k] - 2 * r == pytest.approx(ref, abs=TOL), k
        else:
            assert mine[k] - 2 * r < 1e-6


def _inside_box_coal(a, b, r, space: InstallationSpace) -> float:
    """Clearance to the box's boundary: min over the six outer half-spaces (Coal)."""
    rot, c, h = rot_rpy(0, 0, space.yaw_rad), np.asarray(space.position_m), \
        np.asarray(space.size_m) / 2
    g, t = capsule(a, b, r)
    out = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = sign * rot[:, axis]
            # solid where n.x >= n.c + h: Halfspace(-n, -(n.c + h))
            hs = coal.Halfspace(-n, -(float(n @ c) + h[axis]))
            out.append(coal_distance(g, t, hs, coal.Transform3s()))
    return min(out)


def test_inside_installation_space():
    rng = np.random.default_rng(3)
    box = InstallationSpace(SpaceKind.BOX, position_m=(0.1, -0.2, 0.5), size_m=(1.6, 1.2, 1.4),
                            yaw_rad=0.4)
    cyl = InstallationSpace(SpaceKind.CYLINDER, position_m=(0.1, -0.2, 0.0), radius_m=0.9,
                            z_range_m=(-0.2, 1.1))
    for _ in range(300):
        a, b = rng.uniform(-0.8, 1.0, 3), rng.uniform(-0.8, 1.0, 3)
        r = 0.03
        mine = distance.inside_box(a, b, rot_rpy(0, 0, box.yaw_rad),
                                   np.asarray(box.position_m), np.asarray(box.size_m) / 2) - r
        ref = _inside_box_coal(a, b, r, box)
        assert min(box.clearance(a), box.clearance(b)) - r == pytest.approx(mine, abs=1e-12)
        if ref > 1e-6:
            assert mine == pytest.approx(ref, abs=TOL)
        else:
            assert mine < 1e-6
        # vertical cylinder: top and bottom from Coal half-spaces, the wall by brute force
        g, t = capsule(a, b, r)
        top = coal_distance(g, t, coal.Halfspace(np.array([0.0, 0, -1]), -1.1),
                            coal.Transform3s())
        bottom = coal_distance(g, t, coal.Halfspace(np.array([0.0, 0, 1]), -0.2),
                               coal.Transform3s())
        ts = np.linspace(0, 1, 4001)[:, None]
        pts = a + ts * (b - a)
        wall = 0.9 - np.hypot(pts[:, 0] - 0.1, pts[:, 1] + 0.2).max() - r
        ref = min(top, bottom, wall)
        mine = distance.inside_vertical_cylinder(a, b, (0.1, -0.2), 0.9, -0.2, 1.1) - r
        assert min(cyl.clearance(a), cyl.clearance(b)) - r == pytest.approx(mine, abs=1e-12)
        if ref > 1e-6:
            assert mine == pytest.approx(ref, abs=1e-6)
        else:
            assert mine < 1e-6


def test_pair_rule():
    """Same and neighbouring links are not checked; a zero-length link does not separate its
    neighbours; a drive belongs to both links of its joint."""
    from synth_cli.chain import Chain, Joint, JointType, Placement
    j = [Joint(JointType.R, a=0.3), Joint(JointType.R), Joint(JointType.R, a=0.3),
         Joint(JointType.R, a=0.2)]
    chain = Chain("c", tuple(j), ee=Placement(x=0.1))
    # link0 has no body (joint 1 has zero offset), link1: O1..O2 with a2 = 0 -> no body
    bodies = RobotBodies(chain, BodySettings(link_radius_m=0.02, drive_radius_m=0.03,
                                             drive_length_m=0.1))
    names = bodies.names
    assert [n for n in names if n.startswith("link")] == ["link0", "link2", "link3", "link4"]
    pairs = {(names[i], names[k]) for i, k in bodies.self_pairs}
    assert ("link0", "link2") not in pairs  # link 1 is zero: link 0 and 2 are neighbours
    assert ("link0", "link3") in pairs and ("link2", "link4") in pairs
    assert ("link2", "link3") not in pairs
    assert ("link0", "drive4") in pairs and ("link2", "drive4") not in pairs
    assert not RobotBodies(chain, BodySettings(self_collision=False)).self_pairs
