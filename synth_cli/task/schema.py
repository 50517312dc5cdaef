"""A task as typed data: frozen dataclasses and enums, built by `load.load_task`.

Poses are given in the world frame. A waypoint lists the task coordinates of its DoF:
2T1R `[x, y, yaw]` (the motion plane is the world x-y plane, z = 0), 3T1R `[x, y, z, yaw]`,
3T3R `[x, y, z, roll, pitch, yaw]` with R = RotZ(yaw) RotY(pitch) RotX(roll). SI units.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from pathlib import Path

from ..bodies.shapes import BodySettings, Environment
from ..dof import TaskDoF

Vec3 = tuple[float, float, float]
Range = tuple[float, float]


class Profile(enum.Enum):
    """Time law of one rest-to-rest segment between waypoints."""

    QUINTIC = "quintic"
    TRAPEZOIDAL = "trapezoidal"


class Hessian(enum.Enum):
    """IPOPT's Hessian. Exact is the robust default; L-BFGS is 2-3x faster per 6-joint
    structure where it converges (the industrial 6R) but stalls on most enumerated ones."""

    EXACT = "exact"
    LIMITED_MEMORY = "limited-memory"


@dataclass(frozen=True)
class Waypoints:
    """Poses joined by rest-to-rest segments, straight in position, geodesic in orientation.

    Segment durations come from `durations_s` when given, else from the velocity and
    acceleration limits (the slower of translation and rotation decides)."""

    poses: tuple[tuple[float, ...], ...]
    profile: Profile = Profile.QUINTIC
    max_velocity_m_s: float = 0.5
    max_acceleration_m_s2: float = 2.0
    max_angular_velocity_rad_s: float = 1.5
    max_angular_acceleration_rad_s2: float = 6.0
    durations_s: tuple[float, ...] | None = None


@dataclass(frozen=True)
class CsvSamples:
    """Samples read from a CSV file with header `t,x,y,z,roll,pitch,yaw` (s, m, rad)."""

    path: Path


@dataclass(frozen=True)
class Payload:
    mass_kg: float = 0.0
    com_m: Vec3 = (0.0, 0.0, 0.0)  # in the end-effector frame
    inertia_kgm2: tuple[Vec3, Vec3, Vec3] = ((0.0, 0.0, 0.0),) * 3  # about the centre of mass


@dataclass(frozen=True)
class BaseRegion:
    """Box for the base origin in the world frame; a coordinate with lo == hi is fixed."""

    x_m: Range = (0.0, 0.0)
    y_m: Range = (0.0, 0.0)
    z_m: Range = (0.0, 0.0)
    yaw_free: bool = True
    yaw_rad: float = 0.0  # used when yaw_free is false


@dataclass(frozen=True)
class LinkLengths:
    """Bounds of the free length parameters by MDH kind: `a`, and `d` (also used for `b`).
    Negative values are allowed (a negative a is a link pointing the other way)."""

    a_m: Range = (-1.0, 1.0)
    d_m: Range = (-1.0, 1.0)


@dataclass(frozen=True)
class JointLimits:
    revolute_rad: Range = (-170 * math.pi / 180, 170 * math.pi / 180)
    prismatic_m: Range = (-0.5, 0.5)


@dataclass(frozen=True)
class Conditioning:
    """Bound of the 2-norm condition number of the task Jacobian, translational rows divided
    by `characteristic_length_m`; checked along the whole trajectory."""

    max_condition: float = 50.0
    characteristic_length_m: float = 0.5


@dataclass(frozen=True)
class ObjectiveWeights:
    effort: float = 1.0
    size: float = 0.1
    joint_velocity: float = 0.0
    condition: float = 0.0
    effort_reference_nm: float = 10.0


@dataclass(frozen=True)
class SolverSettings:
    starts: int = 8
    candidates: int = 3
    keypoints: int = 20
    max_iter: int = 150
    tol: float = 1e-6
    constr_viol_tol: float = 1e-8
    hessian: Hessian = Hessian.EXACT
    # unscreened starts IPOPT tries when no sampled design reaches every keypoint inside the
    # limits; 0: such a structure is infeasible at once (in two full 3T3R runs these starts
    # never gave a feasible structure, 0 of 98, and cost ~360 s of CPU)
    fallback_starts: int = 0
    # stop the multistart when the first F starts all failed with the same IPOPT status
    # (0: never; measured on 78 structures of the three examples, F = 2-4 changed no status)
    stop_after_failures: int = 0
    # stop the multistart once F starts ended with IPOPT's Infeasible_Problem_Detected
    # before any start converged (starts at the iteration cap do not count: with bodies they
    # may converge with more iterations); 0: never. Whole runs of the examples
    # (docs/performance.md "Issue 15: stop after the first infeasible start"): F = 1 kept
    # every status and objective of F = 2 (the default until December 2026) and takes 37 %
    # off the loop 2 of the structures that end infeasible in IPOPT
    stop_after_infeasible: int = 1


@dataclass(frozen=True)
class DriveTrain:
    """Loop 3 (drive-train and link-tube selection) settings."""

    objective: str = "mass"  # "mass", "energy", "deflection" or a pair such as "mass,energy"
    material: str = "Al 6061-T6"  # tube material, by name in the tube catalog
    safety_factor: float = 2.0  # von Mises stress against yield strength / safety factor
    stress: bool = True
    population: int = 100
    generations: int = 100
    stall_generations: int = 25
    # start each GA after the structure's first from the final population of the best
    # feasible design so far (its best 10 %; the rest random)
    warm_start: bool = True


@dataclass(frozen=True)
class Accuracy:
    """Tool-point accuracy limits (docs/drivetrain.md); a limit left out is not imposed."""

    max_deviation_m: float | None = None          # elastic deviation (gears + tubes), any sample
    max_payload_deviation_m: float | None = None  # its payload-induced part
    min_natural_frequency_hz: float | None = None  # each joint's sqrt(K1 / J_load) / 2 pi
    encoder_revolute_rad: float = 7 / 3600 * math.pi / 180     # 7 arcsec
    encoder_prismatic_m: float = 10e-6


@dataclass(frozen=True)
class Catalogs:
    """Catalog files for loop 3 (paths resolved against the task file's folder)."""

    motors: Path | None = None
    gears: Path | None = None
    linear_drives: Path | None = None
    tubes: Path | None = None


@dataclass(frozen=True)
class Task:
    name: str
    dof: TaskDoF
    trajectory: Waypoints | CsvSamples
    n_samples: int = 1000
    gravity_m_s2: Vec3 = (0.0, 0.0, -9.81)
    payload: Payload = field(default_factory=Payload)
    tool_offset_m: Vec3 = (0.0, 0.0, 0.0)  # end-effector origin in the last joint frame
    base: BaseRegion = field(default_factory=BaseRegion)
    link_lengths: LinkLengths = field(default_factory=LinkLengths)
    joint_limits: JointLimits = field(default_factory=JointLimits)
    conditioning: Conditioning = field(default_factory=Conditioning)
    objective: ObjectiveWeights = field(default_factory=ObjectiveWeights)
    solver: SolverSettings = field(default_factory=SolverSettings)
    seed: int = 0
    catalogs: Catalogs = field(default_factory=Catalogs)
    drivetrain: DriveTrain = field(default_factory=DriveTrain)
    environment: Environment = field(default_factory=Environment)
    bodies: BodySettings = field(default_factory=BodySettings)
    accuracy: Accuracy | None = None  # None: not evaluated (results as without the key)
    source: Path | None = None
