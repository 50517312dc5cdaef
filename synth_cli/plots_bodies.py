"""Robot bodies and the environment drawn to scale on a matplotlib 3-D axes (mplot3d).

Meshes are built here in world coordinates (numpy) and handed to matplotlib unchanged:
- a capsule (link, tool; a sphere for the payload and spherical obstacles: a == b): every
  vertex lies at exactly the radius from the segment a-b;
- a closed cylinder (drive housing on its joint axis, cylindrical obstacle) from end a to b;
- a box obstacle: its six faces; the floor: a translucent square at its height; the
  installation space: a wireframe (box edges, or the two end circles and eight verticals of
  the vertical cylinder).
Every artist's gid names what it shows (`body <name>`, `obstacle <name>`, `floor`,
`installation space`); `equal_axes` makes the three axes one scale.
"""

from __future__ import annotations

import numpy as np

from .bodies import Environment, ShapeKind, SpaceKind
from .chain import rot_rpy

COLOURS = {"link": "tab:blue", "tool": "tab:gray", "payload": "gold", "drive": "slateblue",
           "motor": "midnightblue", "transmission": "darkorange"}
OBSTACLE, FLOOR, SPACE, CLOSEST = "sienna", "darkseagreen", "tab:green", "tab:red"
TRAJECTORY = "black"
N_AROUND = 24


def _frame(a, b):
    """(w, u, v, length): unit axis a->b (z when a == b) and two unit normals."""
    d = np.asarray(b, float) - np.asarray(a, float)
    length = float(np.linalg.norm(d))
    w = d / length if length > 1e-12 else np.array([0.0, 0.0, 1.0])
    helper = np.eye(3)[int(np.argmin(np.abs(w)))]
    u = np.cross(w, helper)
    u /= np.linalg.norm(u)
    return w, u, np.cross(w, u), length


def _revolve(a, b, axial, radial):
    """Grids X, Y, Z of the surface of revolution about a->b with profile (axial, radial)."""
    w, u, v, _ = _frame(a, b)
    th = np.linspace(0.0, 2 * np.pi, N_AROUND + 1)
    ring = np.cos(th)[None, :, None] * u + np.sin(th)[None, :, None] * v
    pts = (np.asarray(a, float) + np.asarray(axial)[:, None, None] * w
           + np.asarray(radial)[:, None, None] * ring)
    return pts[..., 0], pts[..., 1], pts[..., 2]


def capsule_mesh(a, b, radius: float, n_cap: int = 8):
    """The capsule of radius `radius` around a-b (the sphere at a when a == b)."""
    length = _frame(a, b)[3]
    phi = np.linspace(-np.pi / 2, 0.0, n_cap + 1)
    axial = np.concatenate([radius * np.sin(phi), length - radius * np.sin(phi[::-1])])
    radial = np.concatenate([radius * np.cos(phi), radius * np.cos(phi[::-1])])
    return _revolve(a, b, axial, radial)


def cylinder_mesh(a, b, radius: float):
    """The closed cylinder of radius `radius` from end a to end b."""
    length = _frame(a, b)[3]
    return _revolve(a, b, [0.0, 0.0, length, length], [0.0, radius, radius, 0.0])


def box_corners(centre, rotation, size) -> np.ndarray:
    """The 8 corners (8, 3) of a box with full sizes `size`; corner k has signs bits of k."""
    signs = np.array([[(k >> i & 1) * 2 - 1 for i in range(3)] for k in range(8)], float)
    return np.asarray(centre, float) + (signs * np.asarray(size) / 2) @ np.asarray(rotation).T


_FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))
_EDGES = ((0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7),
          (0, 4), (1, 5), (2, 6), (3, 7))


def _surface(ax, grids, gid, colour, alpha, clip=False):
    art = ax.plot_surface(*grids, color=colour, alpha=alpha, linewidth=0, shade=True,
                          rstride=1, cstride=1, axlim_clip=clip)
    art.set_gid(gid)
    return art


def draw_bodies(ax, bodies, a, b, highlight=(), alpha: float = 0.9) -> list:
    """Every body (name, kind, shape "capsule" or "cylinder", radius_m: a `DesignBody`) with
    world endpoints a, b (nb, 3); bodies named in `highlight` in red; a checked drive capsule
    translucent around its motor and transmission housings."""
    arts = []
    for body, pa, pb in zip(bodies, a, b):
        colour = CLOSEST if body.name in highlight else COLOURS.get(body.kind, "tab:blue")
        mesh = cylinder_mesh if body.shape == "cylinder" else capsule_mesh
        seen = alpha / 3 if body.kind == "drive" else alpha  # the housings show through
        arts.append(_surface(ax, mesh(pa, pb, body.radius_m), f"body {body.name}", colour,
                             seen))
    return arts


def obstacle_mesh(ob):
    """Mesh of an obstacle: six faces (list of (4, 3)) for a box, surface grids otherwise."""
    if ob.kind is ShapeKind.BOX:
        c = box_corners(ob.centre, ob.rotation, ob.size_m)
        return [c[list(f)] for f in _FACES]
    if ob.kind is ShapeKind.SPHERE:
        return capsule_mesh(ob.centre, ob.centre, ob.size_m[0])
    half = ob.rotation[:, 2] * ob.size_m[1] / 2
    return cylinder_mesh(ob.centre - half, ob.centre + half, ob.size_m[0])


def space_edges(space) -> np.ndarray:
    """Line segments (K, 2, 3) of the installation space's wireframe."""
    if space.kind is SpaceKind.BOX:
        c = box_corners(space.position_m, rot_rpy(0.0, 0.0, space.yaw_rad), space.size_m)
        return np.array([c[list(e)] for e in _EDGES])
    th = np.linspace(0.0, 2 * np.pi, 2 * N_AROUND + 1)
    x = space.position_m[0] + space.radius_m * np.cos(th)
    y = space.position_m[1] + space.radius_m * np.sin(th)
    segs = []
    for z in space.z_range_m:
        ring = np.column_stack([x, y, np.full_like(x, z)])
        segs += [ring[k:k + 2] for k in range(len(ring) - 1)]
    for k in range(0, 2 * N_AROUND, N_AROUND // 4):
        segs.append([[x[k], y[k], space.z_range_m[0]], [x[k], y[k], space.z_range_m[1]]])
    return np.array(segs, float)


def obstacle_points(ob) -> np.ndarray:
    """The vertices (K, 3) of an obstacle's mesh."""
    m = obstacle_mesh(ob)
    return np.vstack(m) if isinstance(m, list) else np.stack(m, -1).reshape(-1, 3)


def legend_handles(bodies, env: Environment) -> list:
    """Legend entries for the kinds of bodies and environment parts present."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    kinds = [k for k in COLOURS if any(b.kind == k for b in bodies)]
    out = [Line2D([], [], color=TRAJECTORY, label="trajectory"),
           Line2D([], [], color="0.5", lw=0.6, label="along the trajectory")]
    out += [Patch(color=COLOURS[k], label=k) for k in kinds]
    out.append(Patch(color=CLOSEST, label="tightest pair"))
    if env.obstacles:
        out.append(Patch(color=OBSTACLE, alpha=0.45, label="obstacle"))
    if env.floor_z_m is not None:
        out.append(Patch(color=FLOOR, alpha=0.3, label="floor"))
    if env.space is not None:
        out.append(Line2D([], [], color=SPACE, ls="--", label="installation space"))
    return out


def draw_environment(ax, env: Environment, xy_extent, highlight=()) -> list:
    """Obstacles (those named `obstacle <name>` in `highlight` in red), the floor (a square
    over xy_extent = (x0, x1, y0, y1)) and the installation space, clipped to the axes;
    nothing for an empty environment."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    arts = []
    for ob in env.obstacles:
        gid = f"obstacle {ob.name}"
        colour = CLOSEST if gid in highlight else OBSTACLE
        m = obstacle_mesh(ob)
        if isinstance(m, list):
            art = ax.add_collection3d(Poly3DCollection(m, facecolor=colour, alpha=0.45,
                                                       edgecolor="saddlebrown", lw=0.6,
                                                       axlim_clip=True))
            art.set_gid(gid)
        else:
            art = _surface(ax, m, gid, colour, 0.45, clip=True)
        arts.append(art)
    if env.floor_z_m is not None:
        x0, x1, y0, y1 = xy_extent
        z = env.floor_z_m
        quad = [[(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)]]
        art = ax.add_collection3d(Poly3DCollection(quad, facecolor=FLOOR, alpha=0.3,
                                                   edgecolor="none"))
        art.set_gid("floor")
        art.set_sort_zpos(z - 1e3)  # behind every body: drawn first (all are above it)
        arts.append(art)
    if env.space is not None:
        art = ax.add_collection3d(Line3DCollection(space_edges(env.space), colors=SPACE,
                                                   linewidths=0.8, linestyles="--",
                                                   axlim_clip=True))
        art.set_gid("installation space")
        arts.append(art)
    return arts


def side_azimuth(points, towards, oblique: float = 35.0) -> float:
    """Azimuth (degrees) of a camera looking across the largest horizontal spread of
    `points` (K, 3), from the side of `towards` (3,) (e.g. the trajectory, seen past the
    robot's base), turned by `oblique` degrees so that depth shows."""
    pts = np.asarray(points, float).reshape(-1, 3)[:, :2]
    pts = pts[np.isfinite(pts).all(axis=1)]
    centre = pts.mean(axis=0)
    w, vec = np.linalg.eigh(np.cov((pts - centre).T) + 1e-12 * np.eye(2))
    n = np.array([-vec[1, -1], vec[0, -1]])  # normal to the main direction
    if n @ (np.asarray(towards, float)[:2] - centre) < 0:
        n = -n
    return float(np.degrees(np.arctan2(n[1], n[0]))) + oblique


def equal_axes(ax, points, margin: float = 0.05) -> tuple[float, float, float, float]:
    """One scale on all three axes (a cube around `points` (K, 3)); returns its xy extent."""
    pts = np.asarray(points, float).reshape(-1, 3)
    pts = pts[np.isfinite(pts).all(axis=1)]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre, half = (lo + hi) / 2, max(0.05, float((hi - lo).max()) / 2 + margin)
    for setter, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        setter(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    return centre[0] - half, centre[0] + half, centre[1] - half, centre[1] + half
