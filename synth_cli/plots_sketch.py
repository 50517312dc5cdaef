"""`<name>_sketch.png`: the robot with its bodies to scale in its environment.

The bodies are the stored design's (`bodies.design_bodies`): link capsules with the selected
tube radii, tool capsule, payload sphere, motor and transmission housings as cylinders on the
joint axes. Two 3-D panels with one scale on all axes (orthographic, seen across the largest
horizontal spread; a 2T1R task from above its motion plane), each with the trajectory, thin
stick figures at a few samples along it, the obstacles, the floor and the installation space:
- a close-up (robot, trajectory, obstacles) at the sample of the tightest stored clearance;
- the whole work cell (with the installation space) at the sample of the tightest clearance
  to the environment (the start when nothing of the environment is checked).
The pair of each panel is drawn in red. Results without stored clearances show the start and
the middle of the trajectory.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import plots_bodies as draw
from .results import ResultsReader


@dataclass(frozen=True)
class View:
    """One panel: the sample drawn, its title, the bodies shown in red and whether the axes
    hold the whole work cell (the installation space) or only the robot and the trajectory."""

    sample: int
    title: str
    highlight: tuple[str, ...] = ()
    whole_cell: bool = False


def placed(reader: ResultsReader, result, samples):
    """(design, a, b, joints): the stored design's bodies (`bodies.design_bodies`: checked
    capsules with the stored radii, the motor and transmission housings), their world
    endpoints a, b (S, nb, 3) and the frame origins with the tool point (S, n + 2, 3)."""
    from .bodies import design_bodies, frames_at
    from .symbolic import build_model

    design = design_bodies(result, reader)
    q = result.q[list(samples)]
    a, b = design.world(q)
    frames, t_ee = frames_at(build_model(design.robot.chain), q, design.rho)
    joints = np.concatenate([frames[:, :, :3, 3], t_ee[:, None, :3, 3]], axis=1)
    return design, a, b, joints


def views(reader: ResultsReader, result) -> tuple[View, View]:
    """Close-up at the tightest stored clearance; the whole cell at the tightest clearance to
    the environment (the start without one). Without stored clearances: start and middle."""
    t = reader.trajectory["t"]
    low, pairs = result.clearance_min_m, result.clearance_pairs
    if low is None or not len(low):
        mid = len(result.q) // 2
        return (View(0, f"t = {t[0]:.2f} s (start)"),
                View(mid, f"t = {t[mid]:.2f} s (middle)", whole_cell=True))

    def at(k, what, highlight, whole):
        s = int(result.clearance_sample[k])
        return View(s, f"t = {t[s]:.2f} s: {what} {1e3 * low[k]:.1f} mm\n"
                       f"{pairs[k][0]} - {pairs[k][1]}", highlight, whole)

    k = int(np.argmin(low))
    close = at(k, "tightest clearance", tuple(pairs[k]), False)
    names = {b["name"] for b in result.bodies}
    outer = [i for i, (_, other) in enumerate(pairs) if other not in names]
    if not outer:
        return close, View(0, f"t = {t[0]:.2f} s (start)", whole_cell=True)
    e = min(outer, key=lambda i: low[i])
    return close, at(e, "tightest clearance to the environment", tuple(pairs[e]), True)


def _mesh_points(bodies, a, b) -> np.ndarray:
    return np.vstack([np.stack(draw.capsule_mesh(pa, pb, body.radius_m), -1).reshape(-1, 3)
                      for body, pa, pb in zip(bodies, a, b)] or [np.zeros((0, 3))])


def _panel(ax, view, k, env, bodies, a, b, joints, traj, near, azim, planar) -> None:
    ax.set_proj_type("ortho")
    shown = near + [_mesh_points(bodies, a[k], b[k])]
    if view.whole_cell and env.space is not None:
        shown.append(draw.space_edges(env.space).reshape(-1, 3))
    xy = draw.equal_axes(ax, np.vstack(shown))
    draw.draw_environment(ax, env, xy, view.highlight)
    ax.plot(*traj.T, color=draw.TRAJECTORY, lw=1.5)
    for ghost in joints:
        ax.plot(*ghost.T, "-", color="0.5", lw=0.6, alpha=0.6)
    draw.draw_bodies(ax, bodies, a[k], b[k], view.highlight)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=20, azim=azim)
    if planar:  # the motion plane, seen from above
        ax.view_init(elev=90, azim=-90)
        ax.set_zticks([])
        ax.set_zlabel("")
    ax.set_title(view.title, fontsize=9)


def sketch_figure(reader: ResultsReader, name: str, poses: int = 8):
    """(figure, views): the two panels (`views`) with `poses` stick figures along the
    trajectory."""
    from .plots import _plt

    plt = _plt()
    r = reader.structure(name)
    panels = views(reader, r)
    ghosts = list(np.linspace(0, len(r.q) - 1, poses).astype(int))
    design, a, b, joints = placed(reader, r, [v.sample for v in panels] + ghosts)
    bodies, env = design.bodies, design.environment
    traj = reader.trajectory["position"]
    near = [traj, joints.reshape(-1, 3)] + [draw.obstacle_points(ob) for ob in env.obstacles]
    if env.floor_z_m is not None:
        near.append(np.array([[traj[0, 0], traj[0, 1], env.floor_z_m]]))
    azim = draw.side_azimuth(np.vstack(near[:2]), traj.mean(axis=0))
    planar = str(r.structure.get("ee_dof", "")) == "110001"  # 2T1R: x, y and the yaw
    fig = plt.figure(figsize=(12, 6.2))
    for k, view in enumerate(panels):
        _panel(fig.add_subplot(1, 2, k + 1, projection="3d"), view, k, env, bodies, a, b,
               joints[len(panels):], traj, near, azim, planar)
    fig.suptitle(f"{name}: bodies to scale" + ("" if env.empty else " in the work cell"))
    fig.legend(handles=draw.legend_handles(bodies, env), loc="lower center", ncol=8,
               fontsize=8, frameon=False)
    return fig, panels


def plot_sketch(reader: ResultsReader, name: str, out: Path, poses: int = 8) -> Path:
    from .plots import _plt

    fig, _ = sketch_figure(reader, name, poses)
    path = out / f"{name}_sketch.png"
    fig.savefig(path, dpi=110)  # no tight_layout: it fights 3-D axes
    _plt().close(fig)
    return path
