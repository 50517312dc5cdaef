"""Configuration of loop 3: objectives, material, safety factor, GA and evaluation settings."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..symbolic.inertia import barycentric_to_delta


class Objective(enum.Enum):
    MASS = "mass"        # total mass of drives and link tubes, kg
    ENERGY = "energy"    # mechanical energy drawn by the motors, J (power-flow direction)
    DEFLECTION = "deflection"  # worst tool-point deviation along the trajectory, m


def parse_objectives(text: str) -> tuple[Objective, ...]:
    """'mass', 'energy' or 'mass,energy' -> objectives (a Pareto front for two)."""
    out = []
    for part in str(text).split(","):
        try:
            out.append(Objective(part.strip()))
        except ValueError:
            raise ConfigError(f"objective {part.strip()!r}: choose from "
                              f"{', '.join(o.value for o in Objective)}") from None
    if len(set(out)) != len(out):
        raise ConfigError(f"objectives {text!r}: repeated objective")
    return tuple(out)


@dataclass(frozen=True)
class Payload:
    """A rigid payload on the last link: mass, centre of mass and inertia about it, both in the
    end-effector frame."""

    mass_kg: float = 0.0
    com_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia_kgm2: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # XX XY XZ YY YZ ZZ

    def __post_init__(self):
        if not (np.isfinite(self.mass_kg) and self.mass_kg >= 0):
            raise ConfigError(f"payload mass must be a non-negative number, got {self.mass_kg!r}")
        if len(self.com_m) != 3 or len(self.inertia_kgm2) != 6:
            raise ConfigError("payload: com_m needs 3 entries and inertia_kgm2 6 "
                              "(XX, XY, XZ, YY, YZ, ZZ)")

    def delta_in_frame(self, rot: np.ndarray, pos: np.ndarray) -> np.ndarray:
        """delta (10) of the payload in a frame where the end-effector frame is (rot, pos)."""
        xx, xy, xz, yy, yz, zz = self.inertia_kgm2
        ic = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)
        com = pos + rot @ np.asarray(self.com_m, dtype=float)
        return barycentric_to_delta(self.mass_kg, com, rot @ ic @ rot.T)


@dataclass(frozen=True)
class Accuracy:
    """Tool-point accuracy limits (None: no limit) and encoder resolutions (docs/drivetrain.md).
    max_deviation_m bounds the elastic deviation (gears + tubes) at every sample,
    max_payload_deviation_m its payload-induced part, min_natural_frequency_hz each joint's
    estimate sqrt(K1 / J_load) / 2 pi."""

    max_deviation_m: float | None = None
    max_payload_deviation_m: float | None = None
    min_natural_frequency_hz: float | None = None
    encoder_revolute_rad: float = 7 / 3600 * np.pi / 180       # 7 arcsec
    encoder_prismatic_m: float = 10e-6

    def __post_init__(self):
        for name in ("max_deviation_m", "max_payload_deviation_m", "min_natural_frequency_hz",
                     "encoder_revolute_rad", "encoder_prismatic_m"):
            v = getattr(self, name)
            if v is not None and not (np.isfinite(v) and v > 0):
                raise ConfigError(f"accuracy: {name} must be positive, got {v!r}")

    @property
    def constrained(self) -> bool:
        return any(v is not None for v in (self.max_deviation_m, self.max_payload_deviation_m,
                                           self.min_natural_frequency_hz))


@dataclass(frozen=True)
class SelectionSettings:
    """Loop 3 settings. The GA is (mu + lambda) with feasibility-first ranking and re-mutation of
    duplicates for one objective, pymoo's NSGA-II for two."""

    objectives: tuple[Objective, ...] = (Objective.MASS,)
    material: str = "Al 6061-T6"
    safety_factor: float = 2.0
    stress: bool = True
    population: int = 100
    generations: int = 100
    stall_generations: int = 25
    crossover_rate: float = 0.9
    mutation_rate: float | None = None   # per gene; default 1 / number of genes
    # designs per evaluation block: a default population is one block (n rows x 1000 samples x
    # 128 designs in float32 stay in a 2 MiB L2 up to n = 4; 25 % faster than 64 in float32)
    chunk: int = 128
    dtype: str = "float64"               # "float32" halves memory traffic (about 1e-7 relative)
    # the GA's own evaluations (select_drivetrain); its final population is re-evaluated in
    # float64, so every reported value is float64 and only the GA's path may differ
    ga_dtype: str = "float32"
    threads: int = 1                     # Python threads splitting a population (BLAS at 1)
    accuracy: Accuracy | None = None     # tool-point accuracy limits (None: not evaluated)
    # a warm-started GA (select_drivetrain's `initial`) starts from this share of the given
    # ranked population (its best designs, at least one), the rest drawn at random
    warm_start_share: float = 0.1

    def __post_init__(self):
        if isinstance(self.objectives, str):
            object.__setattr__(self, "objectives", parse_objectives(self.objectives))
        checks = [(self.safety_factor > 0, "safety_factor must be positive"),
                  (self.population >= 4, "population must be at least 4"),
                  (self.generations >= 1, "generations must be at least 1"),
                  (self.stall_generations >= 1, "stall_generations must be at least 1"),
                  (0 <= self.crossover_rate <= 1, "crossover_rate must be in [0, 1]"),
                  (self.chunk >= 1, "chunk must be at least 1"),
                  (0 < self.warm_start_share <= 1, "warm_start_share must be in (0, 1]"),
                  (self.dtype in ("float64", "float32"), "dtype must be float64 or float32"),
                  (self.ga_dtype in ("float64", "float32"),
                   "ga_dtype must be float64 or float32"),
                  (self.threads >= 1, "threads must be at least 1"),
                  (1 <= len(self.objectives) <= 2, "one or two objectives")]
        for ok, msg in checks:
            if not ok:
                raise ConfigError(f"selection settings: {msg}")
