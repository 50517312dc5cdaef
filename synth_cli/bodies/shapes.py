"""The environment as data: obstacles, floor and installation space (world frame, SI units).

Obstacles are boxes (full sizes), finite cylinders (along their local z axis, full length) and
spheres, each with a position and roll-pitch-yaw orientation (R = RotZ(yaw) RotY(pitch)
RotX(roll), the task's convention). The floor is the half-space below `floor_z_m`. The
installation space is a box or a vertical cylinder that every moving body must stay inside.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from ..chain import rot_rpy

Vec3 = tuple[float, float, float]
# the exact check of every sample (loop 2's candidates, the final design) accepts clearances
# this much below the safety distance: rounding of the distances
CHECK_TOLERANCE_M = 1e-6


class ShapeKind(enum.Enum):
    BOX = "box"
    CYLINDER = "cylinder"
    SPHERE = "sphere"


@dataclass(frozen=True)
class Obstacle:
    """A fixed body of the work cell. size_m: box (x, y, z) full sizes; cylinder (radius,
    length); sphere (radius,)."""

    name: str
    kind: ShapeKind
    size_m: tuple[float, ...]
    position_m: Vec3 = (0.0, 0.0, 0.0)
    rpy_rad: Vec3 = (0.0, 0.0, 0.0)

    @property
    def rotation(self) -> np.ndarray:
        return rot_rpy(*self.rpy_rad)

    @property
    def centre(self) -> np.ndarray:
        return np.asarray(self.position_m, dtype=float)

    def sdf(self, p) -> np.ndarray:
        """Signed distance of points p (..., 3) to the obstacle."""
        from .distance import box_sdf, cylinder_sdf
        p = np.asarray(p, dtype=float)
        if self.kind is ShapeKind.BOX:
            return box_sdf(p, self.rotation, self.centre, np.asarray(self.size_m) / 2)
        if self.kind is ShapeKind.CYLINDER:
            return cylinder_sdf(p, self.rotation, self.centre, self.size_m[0],
                                self.size_m[1] / 2)
        return np.linalg.norm(p - self.centre, axis=-1) - self.size_m[0]


class SpaceKind(enum.Enum):
    BOX = "box"
    CYLINDER = "cylinder"  # vertical


@dataclass(frozen=True)
class InstallationSpace:
    """box: centre position_m, full size_m (x, y, z), yaw_rad about the vertical;
    cylinder: axis through position_m (x, y), radius_m, heights z_range_m."""

    kind: SpaceKind
    position_m: Vec3 = (0.0, 0.0, 0.0)
    size_m: Vec3 = (0.0, 0.0, 0.0)
    yaw_rad: float = 0.0
    radius_m: float = 0.0
    z_range_m: tuple[float, float] = (0.0, 0.0)

    def clearance(self, p) -> np.ndarray:
        """Distance of points p inside the space to its boundary (negative outside)."""
        from .distance import box_sdf, cylinder_sdf
        p = np.asarray(p, dtype=float)
        if self.kind is SpaceKind.BOX:
            return -box_sdf(p, rot_rpy(0.0, 0.0, self.yaw_rad),
                            np.asarray(self.position_m, float), np.asarray(self.size_m) / 2)
        lo, hi = self.z_range_m
        centre = np.array([self.position_m[0], self.position_m[1], (lo + hi) / 2])
        return -cylinder_sdf(p, np.eye(3), centre, self.radius_m, (hi - lo) / 2)


@dataclass(frozen=True)
class Environment:
    obstacles: tuple[Obstacle, ...] = ()
    floor_z_m: float | None = None
    space: InstallationSpace | None = None
    safety_distance_m: float = 0.01

    @property
    def empty(self) -> bool:
        return not self.obstacles and self.floor_z_m is None and self.space is None

    @property
    def check_bound_m(self) -> float:
        """The smallest clearance the exact check of every sample accepts: the safety
        distance less CHECK_TOLERANCE_M (loop 2's candidates `kinematics.ik.check_trajectory`,
        the final design `pipeline.bodies.final_bodies`)."""
        return self.safety_distance_m - CHECK_TOLERANCE_M


@dataclass(frozen=True)
class BodySettings:
    """The nominal bodies of loop 2: link capsule radius, tool capsule (from the last joint
    frame to the tool point) and payload sphere radii (0: no such body), the drive housing
    (radius and length of the cylinder at each joint along its axis; 0: none) and whether
    self-collision is checked.

    `sizes_m` replaces the nominal size of single bodies by name: (name, radius_m, length_m),
    the length used for drive housings only (0 keeps the nominal one). It is not a task key:
    the pipeline sets it to the selected tubes' outer radii and drive housings for rounds 2
    and 3 of loop 2 and for the final check (`synth_cli.pipeline.bodies`). Names that are no
    body of the chain are ignored."""

    link_radius_m: float = 0.02
    tool_radius_m: float = 0.0
    payload_radius_m: float = 0.0
    drive_radius_m: float = 0.0
    drive_length_m: float = 0.0
    self_collision: bool = True
    sizes_m: tuple[tuple[str, float, float], ...] = ()

    def size_of(self, name: str, radius_m: float, length_m: float = 0.0
                ) -> tuple[float, float]:
        """(radius, length) of body `name` whose nominal size is (radius_m, length_m)."""
        for key, radius, length in self.sizes_m:
            if key == name:
                return float(radius), float(length) if length > 0 else length_m
        return radius_m, length_m
