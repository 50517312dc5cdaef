"""Loop 2: kinematic dimensional synthesis of one structure with IPOPT, and the inverse
kinematics along the whole trajectory.

`synthesize(structure, task, rng, *, links=..., warm_start=...) -> KinematicResult` is the
entry point (no click). The NLP of a (structure, task, trajectory) is built once per process
(`problems.cached_problem`); the nominal links are its parameters, and later rounds start
from earlier candidates (`warm_start`).
"""

from .multistart import synthesize
from .nominal import NominalLinks
from .result import (Candidate, KinematicResult, Objectives, ResultStatus, SolverStatus,
                     StartRecord, TrajectoryCheck)

__all__ = ["synthesize", "NominalLinks", "Candidate", "KinematicResult", "Objectives",
           "ResultStatus", "SolverStatus", "StartRecord", "TrajectoryCheck"]
