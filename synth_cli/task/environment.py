"""The task's `environment:` and `bodies:` sections -> `Environment`, `BodySettings`; and the
checks of the environment against the sampled trajectory (one ConfigError line each)."""

from __future__ import annotations

import numpy as np

from ..bodies.shapes import (BodySettings, Environment, InstallationSpace, Obstacle,
                             ShapeKind, SpaceKind)
from ..errors import ConfigError

_OBSTACLE_KEYS = {ShapeKind.BOX: ("size_m",), ShapeKind.CYLINDER: ("radius_m", "length_m"),
                  ShapeKind.SPHERE: ("radius_m",)}
_SPACE_KEYS = {SpaceKind.BOX: ("kind", "position_m", "size_m", "yaw_rad"),
               SpaceKind.CYLINDER: ("kind", "position_m", "radius_m", "z_range_m")}


def parse_environment(r, value) -> Environment:
    key = "environment"
    value = r.mapping(value, key, ("obstacles", "floor_z_m", "installation_space",
                                   "safety_distance_m"))
    kw = {}
    if "safety_distance_m" in value:
        kw["safety_distance_m"] = r.number(value["safety_distance_m"],
                                           f"{key}.safety_distance_m", 0.0)
    if "floor_z_m" in value:
        kw["floor_z_m"] = r.number(value["floor_z_m"], f"{key}.floor_z_m")
    obstacles = value.get("obstacles", [])
    if not isinstance(obstacles, list):
        r.fail(f"{key}.obstacles", f"expected a list of obstacles, got {obstacles!r}")
    kw["obstacles"] = tuple(_obstacle(r, ob, f"{key}.obstacles[{i}]", i)
                            for i, ob in enumerate(obstacles))
    names = [ob.name for ob in kw["obstacles"]]
    dup = [n for n in names if names.count(n) > 1]
    if dup:
        r.fail(f"{key}.obstacles", f"obstacle name {dup[0]!r} given twice")
    if "installation_space" in value:
        kw["space"] = _space(r, value["installation_space"], f"{key}.installation_space")
    return Environment(**kw)


def _kind(r, value, key, kinds, what):
    if not isinstance(value, dict) or "kind" not in value:
        r.fail(key, f"expected a mapping with a kind ({', '.join(k.value for k in kinds)})")
    try:
        return kinds(str(value["kind"]).strip().lower())
    except ValueError:
        r.fail(f"{key}.kind", f"unknown {what} kind {value['kind']!r}; expected one of "
               f"{', '.join(k.value for k in kinds)}")


def _obstacle(r, value, key, index) -> Obstacle:
    kind = _kind(r, value, key, ShapeKind, "body")
    sizes = _OBSTACLE_KEYS[kind]
    value = r.mapping(value, key, ("name", "kind", "position_m", "rpy_rad", *sizes))
    for s in sizes:
        if s not in value:
            r.fail(f"{key}.{s}", f"missing (a {kind.value} needs {', '.join(sizes)})")
    pos = lambda v, k: r.number(v, k, 0.0, open_lo=True)  # noqa: E731
    if kind is ShapeKind.BOX:
        size = r.vector(value["size_m"], f"{key}.size_m", 3, lo=0.0, open_lo=True)
    else:
        size = tuple(pos(value[s], f"{key}.{s}") for s in sizes)
    name = value.get("name", f"{kind.value}{index}")
    if not isinstance(name, str) or not name.strip():
        r.fail(f"{key}.name", f"expected a non-empty string, got {name!r}")
    return Obstacle(name.strip(), kind, size,
                    r.vector(value.get("position_m", [0, 0, 0]), f"{key}.position_m", 3),
                    r.vector(value.get("rpy_rad", [0, 0, 0]), f"{key}.rpy_rad", 3))


def _space(r, value, key) -> InstallationSpace:
    kind = _kind(r, value, key, SpaceKind, "installation space")
    value = r.mapping(value, key, _SPACE_KEYS[kind])
    for s in _SPACE_KEYS[kind][1:]:
        if s not in value and s != "yaw_rad":
            r.fail(f"{key}.{s}", f"missing (a {kind.value} installation space needs "
                   f"{', '.join(_SPACE_KEYS[kind][1:])})")
    if kind is SpaceKind.BOX:
        return InstallationSpace(
            kind, position_m=r.vector(value["position_m"], f"{key}.position_m", 3),
            size_m=r.vector(value["size_m"], f"{key}.size_m", 3, lo=0.0, open_lo=True),
            yaw_rad=r.number(value.get("yaw_rad", 0.0), f"{key}.yaw_rad"))
    x, y = r.vector(value["position_m"], f"{key}.position_m", 2)
    z_lo, z_hi = r.range(value["z_range_m"], f"{key}.z_range_m")
    if z_hi <= z_lo:
        r.fail(f"{key}.z_range_m", "the range is empty")
    return InstallationSpace(kind, position_m=(x, y, 0.0),
                             radius_m=r.number(value["radius_m"], f"{key}.radius_m", 0.0,
                                               open_lo=True), z_range_m=(z_lo, z_hi))


def parse_bodies(r, value) -> BodySettings:
    nonneg = lambda v, k: r.number(v, k, 0.0)  # noqa: E731
    fields = {k: nonneg for k in ("link_radius_m", "tool_radius_m", "payload_radius_m",
                                  "drive_radius_m", "drive_length_m")}
    fields["self_collision"] = r.boolean
    value = r.mapping(value, "bodies", tuple(fields))
    settings = BodySettings(**{k: fields[k](v, f"bodies.{k}") for k, v in value.items()})
    if (settings.drive_radius_m > 0) != (settings.drive_length_m > 0):
        r.fail("bodies.drive_length_m", "give both drive_radius_m and drive_length_m (or "
               "neither)")
    return settings


def check_trajectory(task, traj) -> None:
    """The installation space contains every trajectory position; the trajectory does not
    start inside an obstacle or below the floor."""
    with np.errstate(all="ignore"):  # huge coordinates: the comparisons decide, quietly
        _check_trajectory(task, traj)


def _check_trajectory(task, traj) -> None:
    env, where = task.environment, task.source or "task"
    start = np.asarray(traj.position_m[0], dtype=float)
    if env.space is not None:
        inside = env.space.clearance(np.asarray(traj.position_m, dtype=float))
        if inside.min() < 0:
            k = int(np.argmin(inside))
            raise ConfigError(f"{where}: environment.installation_space: does not contain the "
                              f"trajectory (the position at t = {traj.t_s[k]:.3f} s is "
                              f"{-inside[k]:.3f} m outside)")
    for i, ob in enumerate(env.obstacles):
        if float(ob.sdf(start)) < 0:
            raise ConfigError(f"{where}: environment.obstacles[{i}]: the trajectory starts "
                              f"inside obstacle {ob.name!r}")
    if env.floor_z_m is not None and start[2] < env.floor_z_m:
        raise ConfigError(f"{where}: environment.floor_z_m: the trajectory starts "
                          f"{env.floor_z_m - start[2]:.3f} m below the floor")


def describe(task) -> str:
    """Lines for `synth check`: the environment and the bodies."""
    env, b = task.environment, task.bodies
    lines = []
    if env.empty:
        lines.append("  environment: none (no obstacles, floor or installation space)")
    else:
        for ob in env.obstacles:
            size = " x ".join(f"{v:.3g}" for v in ob.size_m)
            what = {"box": "box", "cylinder": "cylinder r x length", "sphere": "sphere r"}
            lines.append(f"  obstacle {ob.name}: {what[ob.kind.value]} {size} m at "
                         f"({', '.join(f'{v:.3g}' for v in ob.position_m)}) m")
        if env.floor_z_m is not None:
            lines.append(f"  floor: solid below z = {env.floor_z_m:.3g} m")
        sp = env.space
        if sp is not None and sp.kind.value == "box":
            lines.append(f"  installation space: box {' x '.join(f'{v:.3g}' for v in sp.size_m)}"
                         f" m centred at ({', '.join(f'{v:.3g}' for v in sp.position_m)}) m, "
                         f"yaw {sp.yaw_rad:.3g} rad")
        elif sp is not None:
            lines.append(f"  installation space: vertical cylinder r {sp.radius_m:.3g} m about "
                         f"({sp.position_m[0]:.3g}, {sp.position_m[1]:.3g}), z in "
                         f"[{sp.z_range_m[0]:.3g}, {sp.z_range_m[1]:.3g}] m")
    extra = [f"tool {1000 * b.tool_radius_m:.0f} mm" if b.tool_radius_m else "",
             f"payload {1000 * b.payload_radius_m:.0f} mm" if b.payload_radius_m else "",
             f"drives {1000 * b.drive_radius_m:.0f} x {1000 * b.drive_length_m:.0f} mm"
             if b.drive_radius_m else ""]
    lines.append(f"  bodies: link radius {1000 * b.link_radius_m:.0f} mm"
                 + "".join(f", {e}" for e in extra if e)
                 + f"; self-collision {'on' if b.self_collision else 'off'}; safety distance "
                 f"{1000 * env.safety_distance_m:.0f} mm")
    return "\n".join(lines)
