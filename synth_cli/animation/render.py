"""Drawing a stored robot along its trajectory into a GIF (Pillow) or MP4 (ffmpeg).

The robot is drawn to scale in one or two orthographic views: the task plane (x-y) for a
planar task, otherwise a top view (x-y) beside a side view (the vertical plane along the
horizontal axis in which the robot moves most). The bodies are those of
`synth_cli.bodies.design_bodies` (`shapes.design_shapes`); each is drawn as its exact
silhouette in the view: a capsule (tube, tool, payload, drive capsule) as the
convex hull of its two end discs, a cylinder (a drive housing) as that of its two end circles. The
trajectory's path is drawn, the tool point marked. At most `max_frames` evenly spaced samples
are drawn (first and last included), so 1000 samples take a few seconds.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from .shapes import design_shapes, endpoints

FORMATS = (".gif", ".mp4")
# kind -> (face colour, edge colour, z order) of the filled shapes
FILL = {"tube": ("lightsteelblue", "steelblue", 2), "capsule": ("lightgray", "gray", 2),
        "drive": ("dimgray", "black", 3)}


@dataclass(frozen=True)
class View:
    title: str
    basis: np.ndarray          # 2 x 3: world directions of the drawing's x and y axes
    labels: tuple[str, str]


_AXES = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}


def _view(title: str, h: str, v: str) -> View:
    return View(f"{title} ({h}-{v})", np.vstack([_AXES[h], _AXES[v]]), (f"{h} (m)", f"{v} (m)"))


def views_for(dof: str, points: np.ndarray) -> tuple[View, ...]:
    """The task plane for 2T1R; otherwise a top view and the side view in which the points
    (K x 3) spread most horizontally."""
    if dof == "2T1R":
        return (_view("task plane", "x", "y"),)
    spread = np.ptp(np.asarray(points)[:, :2], axis=0)
    return (_view("top view", "x", "y"), _view("side view", "x" if spread[0] >= spread[1]
                                                else "y", "z"))


def frame_indices(n_samples: int, max_frames: int = 100) -> np.ndarray:
    """At most max_frames evenly spaced sample indices, the first and the last included."""
    k = max(1, min(int(n_samples), int(max_frames)))
    return np.unique(np.linspace(0, n_samples - 1, k).round().astype(int))


def check_output(path) -> Path:
    """The output file, refused (ConfigError) before anything is drawn when its format is not
    supported here or its folder is missing or not writable."""
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in FORMATS:
        raise ConfigError(f"{out}: output format {out.suffix or '(none)'!r} is not supported; "
                          f"use .gif or .mp4")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise ConfigError(f"{out}: writing .mp4 needs ffmpeg, which is not on the PATH; "
                          f"write a .gif instead")
    if out.is_dir():
        raise ConfigError(f"{out}: is a folder, not a file")
    if not out.parent.is_dir():
        raise ConfigError(f"{out}: folder {out.parent} does not exist")
    if not os.access(out.parent, os.W_OK) or (out.exists() and not os.access(out, os.W_OK)):
        raise ConfigError(f"{out}: not writable")
    return out


def _hull(p: np.ndarray) -> np.ndarray:
    """Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise."""
    pts = sorted(set(map(tuple, np.round(p, 12))))
    if len(pts) < 3:
        return np.array(pts)

    def half(seq):
        out = []
        for q in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (q[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (q[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(q)
        return out[:-1]

    return np.array(half(pts) + half(pts[::-1]))


_CIRCLE = np.linspace(0, 2 * np.pi, 32, endpoint=False)


def capsule_silhouette(a, b, radius: float, basis: np.ndarray) -> np.ndarray:
    """The outline (K x 2) of the capsule of axis a-b (a sphere when a == b) in an
    orthographic view with the drawing axes `basis` (2 x 3): the hull of two discs."""
    ring = radius * np.column_stack([np.cos(_CIRCLE), np.sin(_CIRCLE)])
    ends = np.array([a, b], dtype=float) @ basis.T
    return _hull(np.vstack([ends[0] + ring, ends[1] + ring]))


def silhouette(a, b, radius: float, basis: np.ndarray) -> np.ndarray:
    """The outline (K x 2) of the cylinder of axis a-b and this radius in an orthographic view
    with the drawing axes `basis` (2 x 3)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    axis = b - a
    u = axis / np.linalg.norm(axis)
    e1 = np.cross(u, np.eye(3)[np.argmin(np.abs(u))])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    ring = radius * (np.cos(_CIRCLE)[:, None] * e1 + np.sin(_CIRCLE)[:, None] * e2)
    return _hull(np.vstack([a + ring, b + ring]) @ basis.T)


class _Scene:
    """The figure with its static parts (views, path, axes) drawn once; each frame only the
    robot's artists are drawn over a copy of that background (blitting)."""

    def __init__(self, result, trajectory: dict, dof: str, max_frames: int, dpi: int,
                 stored=None):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.patches import Polygon

        from ..results.robot import chain_of
        from ..symbolic import build_model

        self.plt, self.name, self.n_samples = plt, result.name, len(result.q)
        chain, rho = chain_of(result)
        fk = build_model(chain).fk
        self.idx = frame_indices(len(result.q), max_frames)
        frames, t_ee = [], []
        for k in self.idx:
            f, e = (np.array(x) for x in fk(result.q[k], rho))
            frames.append(f.reshape(4, chain.n + 1, 4).transpose(1, 0, 2))
            t_ee.append(e)
        self.tool = np.array(t_ee)[:, :3, 3]
        self.shapes = design_shapes(result, stored)
        self.a, self.b = endpoints(self.shapes, np.array(frames), np.array(t_ee))
        path = np.asarray(trajectory["position"], dtype=float)
        self.t = np.asarray(trajectory.get("t", np.arange(len(result.q))), dtype=float)
        pts3 = np.concatenate([self.a.reshape(-1, 3), self.b.reshape(-1, 3), path])
        views = views_for(dof, pts3)
        self.fig, axes = plt.subplots(1, len(views), figsize=(5.5 * len(views), 5.5), dpi=dpi,
                                      squeeze=False)
        reach = max([s.radius_m or 0.0 for s in self.shapes] + [0.01])
        self.views = []
        for ax, view in zip(axes[0], views):
            pts = pts3 @ view.basis.T
            lo, hi = pts.min(axis=0) - 1.5 * reach, pts.max(axis=0) + 1.5 * reach
            centre, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 0.05)
            ax.set_xlim(centre[0] - half, centre[0] + half)
            ax.set_ylim(centre[1] - half, centre[1] + half)
            ax.set_aspect("equal")
            ax.set_xlabel(view.labels[0])
            ax.set_ylabel(view.labels[1])
            ax.set_title(view.title, fontsize=9)
            ax.grid(True, lw=0.3)
            p2 = path @ view.basis.T
            ax.plot(p2[:, 0], p2[:, 1], color="tab:orange", lw=1.5, label="path", zorder=1)
            artists = []
            for s in self.shapes:
                if s.kind in FILL:
                    fc, ec, z = FILL[s.kind]
                    art = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, zorder=z, fc=fc,
                                               ec=ec, lw=0.6, alpha=0.9))
                elif s.kind == "marker":
                    art, = ax.plot([], [], "o", ms=7, mfc="dimgray", mec="black", zorder=4)
                else:
                    art, = ax.plot([], [], "-", color="steelblue", lw=1.5, zorder=2)
                artists.append(art)
            tool, = ax.plot([], [], "x", color="tab:red", ms=8, mew=2, zorder=5,
                            label="tool point")
            self.views.append((view, ax, artists, tool))
        axes[0][0].legend(loc="upper right", fontsize=7)
        self.title = self.fig.suptitle(" ")
        for _, _, artists, tool in self.views:
            for art in artists + [tool]:
                art.set_animated(True)
        self.title.set_animated(True)
        self.fig.canvas.draw()
        self.background = self.fig.canvas.copy_from_bbox(self.fig.bbox)

    def __len__(self) -> int:
        return len(self.idx)

    def frame(self, k: int) -> np.ndarray:
        """The RGBA image (H x W x 4) of frame k."""
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        for view, ax, artists, tool in self.views:
            for s, art, pa, pb in zip(self.shapes, artists, self.a[k], self.b[k]):
                if s.kind == "drive":
                    if np.linalg.norm(pb - pa) <= 1e-9:
                        continue  # a zero-length cylinder: nothing to draw
                    art.set_xy(silhouette(pa, pb, s.radius_m, view.basis))
                elif s.kind in FILL:
                    art.set_xy(capsule_silhouette(pa, pb, s.radius_m, view.basis))
                else:
                    xy = np.array([pa, pb]) @ view.basis.T
                    art.set_data(xy[:, 0], xy[:, 1])
                ax.draw_artist(art)
            tp = self.tool[k] @ view.basis.T
            tool.set_data([tp[0]], [tp[1]])
            ax.draw_artist(tool)
        i = self.idx[k]
        self.title.set_text(f"{self.name}   t = {self.t[i]:.3f} s   "
                            f"(sample {i + 1} of {self.n_samples})")
        self.fig.draw_artist(self.title)
        return np.asarray(canvas.buffer_rgba()).copy()

    def close(self) -> None:
        self.plt.close(self.fig)


def animate(result, trajectory: dict, dof: str, output, *, max_frames: int = 100,
            fps: int = 20, dpi: int = 80, progress=None, stored=None) -> int:
    """Write the animation of a stored result (status ok) to `output` (.gif, or .mp4 with
    ffmpeg); the file appears only when complete. progress: a factory(total) of an object
    with update() and close(), or None. stored: the results file's body settings (its
    `ResultsReader`; see `synth_cli.bodies.design_bodies`). Returns the number of frames
    written."""
    from .encode import write_frames

    out = check_output(output)
    scene = _Scene(result, trajectory, dof, max_frames, dpi, stored)
    bar = progress(len(scene)) if progress is not None else None

    def frames():
        for k in range(len(scene)):
            yield scene.frame(k)
            if bar is not None:
                bar.update(1)

    try:
        return write_frames(out, frames(), fps)
    finally:
        scene.close()
        if bar is not None:
            bar.close()
