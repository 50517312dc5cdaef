"""The robot's bodies and every distance computed with them (one owner: loop 2, loop 3, the
results, the plots and the URDF export use this package)."""

from .robot import (Body, BodyKind, Clearances, RadiusBudget, RobotBodies, frames_at,
                    radius_budgets, with_radii)
from .shapes import (BodySettings, Environment, InstallationSpace, Obstacle, ShapeKind,
                     SpaceKind)

__all__ = ["Body", "BodyKind", "BodySettings", "Clearances", "Environment",
           "InstallationSpace", "Obstacle", "RobotBodies", "ShapeKind", "SpaceKind",
           "frames_at", "RadiusBudget", "radius_budgets", "with_radii"]
