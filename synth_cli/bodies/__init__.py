"""The robot's bodies and every distance computed with them (one owner: loop 2, loop 3, the
results, the plots and the URDF export use this package)."""

from .robot import Body, BodyKind, Clearances, RobotBodies, frames_at, place_points
from .budgets import PairGeometry, RadiusBudget, radius_budgets
from .shapes import (BodySettings, Environment, InstallationSpace, Obstacle, ShapeKind,
                     SpaceKind)
from .design import DesignBodies, DesignBody, StoredSettings, design_bodies, stored_settings

__all__ = ["Body", "BodyKind", "BodySettings", "Clearances", "DesignBodies", "DesignBody",
           "Environment", "InstallationSpace", "Obstacle", "PairGeometry", "RobotBodies", "ShapeKind",
           "SpaceKind", "StoredSettings", "design_bodies", "frames_at", "place_points",
           "RadiusBudget", "radius_budgets", "stored_settings"]
