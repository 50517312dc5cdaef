"""Loop 2: kinematic dimensional synthesis of one structure with IPOPT, and the inverse
kinematics along the whole trajectory.

`synthesize(structure, task, rng) -> KinematicResult` is the entry point (no click).
"""

from .multistart import synthesize
from .nominal import NominalLinks
from .result import (Candidate, KinematicResult, Objectives, ResultStatus, SolverStatus,
                     StartRecord, TrajectoryCheck)

__all__ = ["synthesize", "NominalLinks", "Candidate", "KinematicResult", "Objectives",
           "ResultStatus", "SolverStatus", "StartRecord", "TrajectoryCheck"]
