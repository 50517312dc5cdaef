"""`synth plot`'s sketch: bodies to scale and the environment (synth_cli/plots_bodies.py,
plots_sketch.py).

References: the meshes lie on the bodies' surfaces (distances computed here, the obstacles'
and installation space's signed distances of `bodies.shapes`); the drawn artists of a small
scara_cell run are the projections of the bodies placed by Pinocchio's forward kinematics of
the exported URDF, with the radii of the stored tubes and drive housings and the task file's
nominal ones, and the obstacles at the task file's poses (rotation written out here)."""

from __future__ import annotations

import json
import shutil

import h5py
import numpy as np
import pytest
import yaml

from example_runs import TASKS, run_example
from synth_cli import plots_bodies as draw
from synth_cli.bodies import InstallationSpace, Obstacle, ShapeKind, SpaceKind
from synth_cli.cli.main import main
from synth_cli.results import ResultsReader

pin = pytest.importorskip("pinocchio")
RNG = np.random.default_rng(7)
CELL = "S4RRRP1"  # ok in the small run (S4PRRR1 ends infeasible there with the loop-2 active set)


def _point_segment(p, a, b):
    d = b - a
    t = np.clip((p - a) @ d / max(d @ d, 1e-300), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * d - p, axis=1)


def _points(grids):
    return np.stack(grids, -1).reshape(-1, 3)


def _rpy(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


@pytest.mark.parametrize("length", [0.0, 1e-3, 0.4])
def test_capsule_and_cylinder_meshes_lie_on_the_bodies(length):
    a = RNG.normal(size=3)
    w = RNG.normal(size=3)
    b = a + length * w / np.linalg.norm(w)
    r = 0.037
    pts = _points(draw.capsule_mesh(a, b, r))
    np.testing.assert_allclose(_point_segment(pts, a, b), r, atol=1e-12)
    axis = (b - a) / length if length else np.array([0.0, 0.0, 1.0])
    s = (pts - a) @ axis
    assert s.min() == pytest.approx(-r) and s.max() == pytest.approx(length + r)
    if length:
        pts = _points(draw.cylinder_mesh(a, b, r))
        s = (pts - a) @ axis
        radial = np.linalg.norm(pts - a - s[:, None] * axis, axis=1)
        assert s.min() == pytest.approx(0, abs=1e-12) and s.max() == pytest.approx(length)
        assert radial.max() == pytest.approx(r) and radial.min() == pytest.approx(0, abs=1e-12)
        side = (s > 1e-9) & (s < length - 1e-9)
        assert not side.any() or np.allclose(radial[side], r)
        ends = np.isclose(s, 0, atol=1e-12) | np.isclose(s, length)
        assert ends.sum() + side.sum() == len(pts)


def test_obstacle_and_space_meshes_on_their_surfaces():
    rpy = (0.3, -0.4, 1.1)
    box = Obstacle("b", ShapeKind.BOX, (0.3, 0.2, 0.1), (0.5, -0.1, 0.2), rpy)
    corners = draw.box_corners(box.centre, box.rotation, box.size_m)
    signs = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)])
    want = np.array(box.position_m) + (signs * np.array(box.size_m) / 2) @ _rpy(*rpy).T
    np.testing.assert_allclose(corners, want, atol=1e-12)
    faces = draw.obstacle_mesh(box)
    assert len(faces) == 6
    for face in faces:  # four corners on a face: the face centre is on the surface too
        assert {tuple(np.round(c, 12)) for c in face} <= {tuple(np.round(c, 12)) for c in want}
        assert abs(box.sdf(face.mean(axis=0))) < 1e-12
    for ob in (Obstacle("c", ShapeKind.CYLINDER, (0.05, 0.4), (0.1, 0.2, 0.3), rpy),
               Obstacle("s", ShapeKind.SPHERE, (0.12,), (-0.3, 0.0, 0.5))):
        np.testing.assert_allclose(ob.sdf(draw.obstacle_points(ob)), 0.0, atol=1e-12)
    for space in (InstallationSpace(SpaceKind.BOX, (0.1, 0.2, 0.4), (1.0, 0.8, 0.9), 0.5),
                  InstallationSpace(SpaceKind.CYLINDER, (0.1, -0.2, 0.0), radius_m=0.9,
                                    z_range_m=(-0.06, 0.8))):
        pts = draw.space_edges(space).reshape(-1, 3)
        np.testing.assert_allclose(space.clearance(pts), 0.0, atol=1e-12)


def test_equal_axes_and_side_view():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    pts = RNG.normal(size=(50, 3)) * [0.1, 1.0, 0.3]
    draw.equal_axes(ax, pts)
    spans = [np.diff(lim)[0] for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    assert spans == pytest.approx([spans[0]] * 3)
    lo, hi = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()]).T
    assert (pts.min(axis=0) >= lo).all() and (pts.max(axis=0) <= hi).all()
    np.testing.assert_allclose(ax.get_box_aspect() / ax.get_box_aspect()[0], 1.0)
    plt.close(fig)
    # spread along y: the camera looks along x (35 degrees oblique), from the +x side
    line = np.column_stack([np.zeros(20), np.linspace(-1, 1, 20), np.zeros(20)])
    assert draw.side_azimuth(line, (1.0, 0.0, 0.0)) == pytest.approx(35.0)
    assert draw.side_azimuth(line, (-1.0, 0.0, 0.0)) % 360 == pytest.approx(215.0)


@pytest.fixture(scope="module")
def cell(tmp_path_factory):
    """A small run of tasks/scara_cell.yaml (a crate, a table top as floor, a cylindrical
    installation space) for one structure."""
    return run_example("scara_cell", tmp_path_factory.mktemp("cell"), CELL)


def _projected(ax, pts):
    from mpl_toolkits.mplot3d import proj3d
    x, y, _ = proj3d.proj_transform(pts[:, 0], pts[:, 1], pts[:, 2], ax.get_proj())
    return np.column_stack([x, y])


def _assert_drawn(ax, art, want3d, what):
    """The artist's drawn (projected) vertices are exactly the projections of want3d."""
    got = np.vstack([p.vertices for p in art.get_paths()] if hasattr(art, "get_paths")
                    and art.get_paths() else [np.asarray(s) for s in art.get_segments()])
    want = _projected(ax, np.asarray(want3d, float).reshape(-1, 3))
    scale = np.ptp(want, axis=0).max()
    d = np.linalg.norm(got[:, None] - want[None], axis=2)
    assert d.min(axis=1).max() < 1e-9 * scale, f"{what}: a drawn vertex is not on the body"
    assert d.min(axis=0).max() < 1e-9 * scale, f"{what}: part of the body is not drawn"


def _by_gid(ax):
    return {a.get_gid(): a for a in ax.collections if a.get_gid()}


def _reference_bodies(reader, result, q, task):
    """name -> (mesh, a, b, radius) from Pinocchio's FK of the exported URDF: link i a capsule
    from O_i to O_{i+1} (the tool point for the last), radius of the stored tube of link i or
    the task file's nominal one; the payload sphere at its centre of mass; the motor and the
    transmission of joint j cylinders of the stored sizes on link j-1, centred where O_j is
    at q_j = 0, along z_j (Pinocchio's joint placement of j in its parent's frame)."""
    from synth_cli.export.urdf import joint_limits_of, to_urdf
    model = pin.buildModelFromXML(to_urdf(result, joint_limits_of(result,
                                                                  json.loads(reader.task_text))))
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    n = model.nq
    ee = data.oMf[model.getFrameId("ee")]
    origins = [data.oMf[model.getFrameId("base_link")].translation]
    origins += [data.oMi[j].translation for j in range(1, n + 1)] + [ee.translation]
    tubes = result.tubes["outer_diameter_m"]
    out = {}
    for i in range(n + 1):
        a, b = origins[i], origins[i + 1]
        if np.linalg.norm(b - a) < 1e-9:
            continue
        r = tubes[i - 1] / 2 if 1 <= i <= n and np.isfinite(tubes[i - 1]) \
            else task["bodies"]["link_radius_m"]
        out[f"link{i}"] = (draw.capsule_mesh, a, b, r)
    com = ee.act(np.array(task["payload"]["com_m"], float))
    out["payload"] = (draw.capsule_mesh, com, com, task["bodies"]["payload_radius_m"])
    for j in range(1, n + 1):
        rest = data.oMi[model.parents[j]] * model.jointPlacements[j]
        for part in ("motor", "transmission"):
            half = rest.rotation[:, 2] * result.drives[f"{part}_length_m"][j - 1] / 2
            out[f"drive{j}_{part}"] = (draw.cylinder_mesh, rest.translation - half,
                                       rest.translation + half,
                                       result.drives[f"{part}_diameter_m"][j - 1] / 2)
    return out


def test_sketch_draws_the_bodies_and_the_cell_where_pinocchio_puts_them(cell):
    from synth_cli.plots_sketch import sketch_figure
    task = yaml.safe_load((TASKS / "scara_cell.yaml").read_text())
    reader = ResultsReader(cell)
    result = reader.structure(CELL)
    fig, views = sketch_figure(reader, CELL)
    fig.canvas.draw()
    k = int(np.argmin(result.clearance_min_m))
    assert views[0].sample == int(result.clearance_sample[k])
    assert views[0].highlight == result.clearance_pairs[k]
    assert f"{1e3 * result.clearance_min_m[k]:.1f} mm" in views[0].title
    names = {b["name"] for b in result.bodies}
    outer = [i for i, p in enumerate(result.clearance_pairs) if p[1] not in names]
    e = min(outer, key=lambda i: result.clearance_min_m[i])
    assert views[1].highlight == result.clearance_pairs[e] and views[1].whole_cell
    env = task["environment"]
    for ax, view in zip(fig.axes, views):
        arts = _by_gid(ax)
        spans = [np.diff(lim)[0] for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
        assert spans == pytest.approx([spans[0]] * 3)
        want = _reference_bodies(reader, result, result.q[view.sample], task)
        assert {g for g in arts if g.startswith("body ")} == {f"body {n}" for n in want}
        for name, (mesh, a, b, r) in want.items():
            _assert_drawn(ax, arts[f"body {name}"], _points(mesh(a, b, r)), name)
            r_, g_, b_ = arts[f"body {name}"].get_facecolor()[:, :3].mean(axis=0)
            assert (r_ > 2 * g_ and r_ > 2 * b_) == (name in view.highlight), name  # red
        r_, g_, b_ = arts["obstacle crate"].get_facecolor()[:, :3].mean(axis=0)
        assert (r_ > 2 * g_ and r_ > 2 * b_) == ("obstacle crate" in view.highlight)
        crate = env["obstacles"][0]
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        corners = np.array(crate["position_m"]) + signs * np.array(crate["size_m"]) / 2
        _assert_drawn(ax, arts["obstacle crate"], corners, "crate")
        (x0, x1), (y0, y1), z = ax.get_xlim(), ax.get_ylim(), env["floor_z_m"]
        _assert_drawn(ax, arts["floor"], [[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]],
                      "floor")
        assert "installation space" in arts
    whole = fig.axes[1]
    space = env["installation_space"]
    assert whole.get_xlim()[1] - whole.get_xlim()[0] >= 2 * space["radius_m"]
    import matplotlib.pyplot as plt
    plt.close(fig)


def test_synth_plot_writes_the_sketch_also_without_an_environment(cell, tmp_path):
    assert main(["plot", str(cell), "-o", str(tmp_path / "a")]) == 0
    png = tmp_path / "a" / f"{CELL}_sketch.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bare = tmp_path / "bare.h5"  # as written before the environment existed
    shutil.copy(cell, bare)
    with h5py.File(bare, "r+") as f:
        del f.attrs["environment"]
    from synth_cli.plots_sketch import sketch_figure
    fig, _ = sketch_figure(ResultsReader(bare), CELL)
    gids = {a.get_gid() for ax in fig.axes for a in ax.collections}
    assert not {g for g in gids if g and not g.startswith("body ")}
    assert "body link1" in gids
    fig.savefig(tmp_path / "bare.png")
    import matplotlib.pyplot as plt
    plt.close(fig)
    assert (tmp_path / "bare.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
