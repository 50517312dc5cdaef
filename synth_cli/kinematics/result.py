"""Results of loop 2: solver status per start, candidates, and the result of one structure."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from ..chain import Chain


class SolverStatus(enum.Enum):
    """IPOPT's return status, plus the outcomes that never reached IPOPT."""

    SUCCEEDED = "Solve_Succeeded"
    ACCEPTABLE = "Solved_To_Acceptable_Level"
    INFEASIBLE = "Infeasible_Problem_Detected"
    MAX_ITERATIONS = "Maximum_Iterations_Exceeded"
    RESTORATION_FAILED = "Restoration_Failed"
    SEARCH_DIRECTION_TOO_SMALL = "Search_Direction_Becomes_Too_Small"
    DIVERGING = "Diverging_Iterates"
    ERROR_IN_STEP = "Error_In_Step_Computation"
    INVALID_NUMBER = "Invalid_Number_Detected"
    MAX_CPU_TIME = "Maximum_CpuTime_Exceeded"
    OTHER = "other"

    @classmethod
    def from_ipopt(cls, text: str) -> "SolverStatus":
        try:
            return cls(text)
        except ValueError:
            return cls.OTHER

    @property
    def converged(self) -> bool:
        return self in (SolverStatus.SUCCEEDED, SolverStatus.ACCEPTABLE)


class ResultStatus(enum.Enum):
    FEASIBLE = "feasible"
    INFEASIBLE = "infeasible"


@dataclass(frozen=True)
class StartRecord:
    """One IPOPT run from one screened start."""

    status: SolverStatus
    iterations: int
    time_s: float
    objective: float  # weighted, scaled objective at the end of the run
    det_sign: int
    screened: bool  # the start reached every keypoint inside the limits


@dataclass(frozen=True)
class Objectives:
    """Raw objective values at the keypoints and the weighted total IPOPT minimized."""

    effort_n2m2: float  # sum over keypoints and joints of tau^2 (nominal tube inertia)
    size_m: float  # sum of |free link lengths|
    joint_velocity_rad2_s2: float  # sum over keypoints of |qd|^2
    condition_index: float  # mean over keypoints of mean(sigma^2) / geomean(sigma^2) (>= 1)
    total: float


@dataclass(frozen=True)
class TrajectoryCheck:
    """Checks along all N_T samples."""

    max_position_error_m: float
    max_orientation_error_rad: float
    max_condition: float
    min_joint_margin: float  # smallest distance to a joint limit (rad or m); < 0 is a violation
    ok: bool
    reason: str = ""
    clearances: object = None  # synth_cli.bodies.Clearances on all samples (None: unchecked)


@dataclass(frozen=True, eq=False)
class Candidate:
    """One locally optimal design: rho (named, base placement included), the joint
    trajectory on all samples, objective values and solver statistics."""

    chain: Chain  # the structure's chain with rho as nominal values
    rho: tuple[tuple[str, float], ...]
    base: tuple[tuple[str, float], ...]  # x, y, z (m), yaw (rad) of the base in the world
    base_transform: np.ndarray  # (4, 4)
    t_s: np.ndarray  # (N,)
    q: np.ndarray  # (N, n)
    qd: np.ndarray
    qdd: np.ndarray
    objectives: Objectives
    start: StartRecord
    check: TrajectoryCheck

    @property
    def rho_dict(self) -> dict[str, float]:
        return dict(self.rho)

    @property
    def rho_vector(self) -> np.ndarray:
        return np.array([v for _, v in self.rho])


@dataclass(frozen=True, eq=False)
class KinematicResult:
    structure: str
    status: ResultStatus
    reason: str  # empty when feasible
    candidates: tuple[Candidate, ...]
    starts: tuple[StartRecord, ...]
    build_time_s: float
    time_s: float

    @property
    def feasible(self) -> bool:
        return self.status is ResultStatus.FEASIBLE
