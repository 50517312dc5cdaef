"""The result of one structure, as the pipeline hands it to the writer."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .pareto import ParetoFront

if TYPE_CHECKING:
    from ..stiffness.report import AccuracyReport


class Status(enum.Enum):
    OK = "ok"
    INFEASIBLE = "infeasible"
    FAILED = "failed"


@dataclass
class StructureResult:
    """Everything stored for one structure. Arrays are None when the stage was not reached.

    structure: the structure record (JSON form); chain: the optimized chain's joints in the
    same form (loop 2 may set joint offsets, e.g. to centre the joint ranges);
    rho / rho_names: kinematic parameters; base: 4 x 4 base placement in the world frame;
    ee: 4 x 4 end-effector frame relative to the last link frame;
    q, qd, qdd: N_T x n; delta: 10 n (links, drives, payload); rotor_inertia_kgm2: n (reflected
    to the joint); motor, gear: component names per joint; tau: N_T x n joint torques of the
    final design; margins: constraint name -> per-joint margin (1 - used/limit, >= 0 feasible);
    limits: per-joint limits of the selected drives seen at the joint (for plots), e.g.
    peak_torque (N m or N), rated_torque, max_speed (rad/s or m/s);
    tubes: per link outer_diameter_m, wall_m, length_m (NaN: no tube), mass_kg, and material
    (the tubes' material); drives: per joint motor_mass_kg, transmission_mass_kg and the
    housing sizes motor_/transmission_ diameter_m, length_m; mass_breakdown: drives_kg,
    tubes_kg, payload_kg, total_kg (see selection.parts);
    pareto: the front of a multi-objective selection (None for one objective).
    """

    name: str
    status: Status
    message: str = ""
    structure: dict = field(default_factory=dict)
    chain: dict = field(default_factory=dict)
    timings_s: dict[str, float] = field(default_factory=dict)
    objective: float = float("inf")
    rho: np.ndarray | None = None
    rho_names: tuple[str, ...] = ()
    base: np.ndarray | None = None
    ee: np.ndarray | None = None
    q: np.ndarray | None = None
    qd: np.ndarray | None = None
    qdd: np.ndarray | None = None
    delta: np.ndarray | None = None
    rotor_inertia_kgm2: np.ndarray | None = None
    motor: tuple[str, ...] = ()
    gear: tuple[str, ...] = ()
    tau: np.ndarray | None = None
    margins: dict[str, np.ndarray] = field(default_factory=dict)
    limits: dict[str, np.ndarray] = field(default_factory=dict)
    objectives: dict[str, float] = field(default_factory=dict)
    attempts: int = 1
    pareto: ParetoFront | None = None
    bodies: list = field(default_factory=list)  # [{name, kind, links, radius_m, length_m}]
    clearance_pairs: tuple[tuple[str, str], ...] = ()  # (body, other) per checked pair
    clearance_min_m: np.ndarray | None = None  # smallest clearance over the trajectory
    clearance_sample: np.ndarray | None = None  # the sample where it occurs
    tubes: dict[str, np.ndarray] = field(default_factory=dict)
    material: str = ""
    drives: dict[str, np.ndarray] = field(default_factory=dict)
    mass_breakdown: dict[str, float] = field(default_factory=dict)
    accuracy: AccuracyReport | None = None   # tool-point accuracy (results/accuracy.py)

    @property
    def sort_key(self):
        order = {Status.OK: 0, Status.INFEASIBLE: 1, Status.FAILED: 2}
        return (order[self.status], self.objective if np.isfinite(self.objective) else np.inf,
                self.name)
