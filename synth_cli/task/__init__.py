"""Task files: schema (frozen dataclasses and enums), loading with validation, trajectories."""

from .load import load_task, parse_task
from .schema import (BaseRegion, Catalogs, Conditioning, CsvSamples, Hessian, JointLimits,
                     LinkLengths, ObjectiveWeights, Payload, Profile, SolverSettings, Task,
                     Waypoints)
from .trajectory import Trajectory, build_trajectory, rot_rpy

__all__ = ["load_task", "parse_task", "BaseRegion", "Catalogs", "Conditioning", "CsvSamples",
           "Hessian", "JointLimits", "LinkLengths", "ObjectiveWeights", "Payload", "Profile",
           "SolverSettings", "Task", "Waypoints", "Trajectory", "build_trajectory", "rot_rpy"]
