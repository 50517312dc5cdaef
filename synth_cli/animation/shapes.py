"""The bodies of a stored robot as drawable shapes: cylinders between two points.

Each shape has the form of a body of `synth_cli.bodies` (frame indices 0..n for the base and
the link frames, n + 1 for the end-effector frame, a point in each, a radius), so the bodies
module's geometry can be drawn unchanged once the results carry it. Until then they come from
what the results store:
- link i (1..n): a tube from the origin of frame i to that of frame i + 1 (the tool point for
  link n) with the selected tube's outer diameter (loop 3's tube segment); a link without a
  tube, or whose tube is not stored, is drawn as a thin line (radius None);
- the base offset O_0..O_1: a thin line;
- drive j (1..n): its motor and its transmission, each a cylinder of the stored housing
  diameter and length on the joint axis z_j centred at O_j (how `design/delta` places them);
  a marker at O_j when the results store no housing sizes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ORIGIN = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Shape:
    name: str
    kind: str                  # "tube", "line", "drive" (a cylinder) or "marker"
    frame_a: int
    point_a: tuple[float, float, float]
    frame_b: int
    point_b: tuple[float, float, float]
    radius_m: float | None = None


def robot_shapes(n: int, tube_od_m=None, housing_m=None) -> tuple[Shape, ...]:
    """tube_od_m: n outer diameters (NaN or None: no tube known); housing_m: per joint a list
    of (diameter, length) cylinders (motor, transmission), or None (markers)."""
    tube_od_m = [None] * n if tube_od_m is None else list(tube_od_m)
    shapes = [Shape("base", "line", 0, ORIGIN, 1, ORIGIN)]
    for i in range(1, n + 1):
        od = tube_od_m[i - 1]
        known = od is not None and np.isfinite(od) and od > 0
        shapes.append(Shape(f"link{i}", "tube" if known else "line", i, ORIGIN, i + 1, ORIGIN,
                            float(od) / 2 if known else None))
    for j in range(1, n + 1):
        parts = [] if housing_m is None else [
            (float(d), float(length)) for d, length in housing_m[j - 1]
            if np.isfinite(d) and np.isfinite(length) and d > 0 and length > 0]
        if not parts:
            shapes.append(Shape(f"drive{j}", "marker", j, ORIGIN, j, ORIGIN))
        for k, (d, length) in enumerate(sorted(parts, reverse=True)):  # the widest first
            shapes.append(Shape(f"drive{j}" + (f"_{k + 1}" if len(parts) > 1 else ""), "drive",
                                j, (0.0, 0.0, -length / 2), j, (0.0, 0.0, length / 2), d / 2))
    return tuple(shapes)


def stored_geometry(result) -> tuple[np.ndarray | None, list | None]:
    """(tube outer diameter per link, per joint the housing cylinders (diameter, length) of
    its motor and transmission) as far as the results store them: `design/tubes` and
    `design/drives` where present, else the stored design's tubes from its Pareto front (row 0
    is the stored design) and no housings (drives drawn as markers)."""
    tubes = getattr(result, "tubes", None) or {}
    drives = getattr(result, "drives", None) or {}
    od = tubes.get("outer_diameter_m")
    if od is None:
        front = getattr(result, "pareto", None)
        od = front.tube_outer_diameter_m[0] if front is not None and len(front) else None
    housing = None
    parts = ("motor", "transmission")
    if all(f"{p}_{k}_m" in drives for p in parts for k in ("diameter", "length")):
        size = [(np.ravel(drives[f"{p}_diameter_m"]), np.ravel(drives[f"{p}_length_m"]))
                for p in parts]
        housing = [[(d[j], length[j]) for d, length in size] for j in range(len(size[0][0]))]
    return (None if od is None else np.asarray(od, dtype=float)), housing


def endpoints(shapes, frames: np.ndarray, t_ee: np.ndarray):
    """World endpoints a, b (S, n_shapes, 3) from the world frames (S, n + 1, 4, 4) and the
    end-effector frames (S, 4, 4)."""
    allf = np.concatenate([np.asarray(frames, float), np.asarray(t_ee, float)[:, None]], axis=1)

    def place(fi, pts):
        f = allf[:, fi]
        return np.einsum("sbij,bj->sbi", f[..., :3, :3], pts) + f[..., :3, 3]

    return (place([s.frame_a for s in shapes], np.array([s.point_a for s in shapes])),
            place([s.frame_b for s in shapes], np.array([s.point_b for s in shapes])))
