"""The root attribute `environment` (JSON of the task's `environment:` and `bodies:` as
validated, `pipeline.run.environment_json`) back as `Environment` and `BodySettings`."""

from __future__ import annotations

import json

from ..bodies.shapes import (BodySettings, Environment, InstallationSpace, Obstacle,
                             ShapeKind, SpaceKind)


def _tuple(v) -> tuple[float, ...]:
    return tuple(float(x) for x in v)


def read_environment(text: str | None) -> tuple[Environment, BodySettings]:
    """(environment, body settings); a file written before bodies existed (no attribute)
    has no environment and the default bodies."""
    if not text:
        return Environment(), BodySettings()
    doc = json.loads(text)
    env = doc.get("environment") or {}
    obstacles = tuple(Obstacle(o["name"], ShapeKind(o["kind"]), _tuple(o["size_m"]),
                               _tuple(o["position_m"]), _tuple(o["rpy_rad"]))
                      for o in env.get("obstacles", ()))
    s = env.get("space")
    space = None if s is None else InstallationSpace(
        SpaceKind(s["kind"]), _tuple(s["position_m"]), _tuple(s["size_m"]),
        float(s["yaw_rad"]), float(s["radius_m"]), _tuple(s["z_range_m"]))
    floor = env.get("floor_z_m")
    environment = Environment(obstacles, None if floor is None else float(floor), space,
                              float(env.get("safety_distance_m", 0.01)))
    return environment, BodySettings(**doc.get("bodies", {}))
