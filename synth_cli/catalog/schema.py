"""Catalog records: motors, gears, linear drives, tube sizes and materials, in SI units.

Every record keeps its `source` and the names of its fields that are not printed on the sheet
(`estimated`, each with the reason in `notes`), so results can say which numbers are estimates.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field


class GearType(enum.Enum):
    STRAIN_WAVE = "strain-wave"
    PLANETARY = "planetary"


class LinearDriveType(enum.Enum):
    BALL_SCREW = "ball-screw"


@dataclass(frozen=True)
class Motor:
    name: str
    vendor: str
    rated_torque_nm: float
    peak_torque_nm: float
    max_speed_rad_s: float
    rotor_inertia_kgm2: float
    mass_kg: float
    source: str
    rated_speed_rad_s: float | None = None
    diameter_m: float | None = None
    length_m: float | None = None
    estimated: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class Gear:
    name: str
    type: GearType
    ratio: float
    rated_torque_nm: float
    repeated_peak_torque_nm: float
    momentary_peak_torque_nm: float
    max_input_speed_rad_s: float
    input_inertia_kgm2: float
    efficiency: float
    mass_kg: float
    source: str
    diameter_m: float | None = None      # housing (outer) diameter and length
    length_m: float | None = None
    estimated: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    # torsional stiffness (see catalogs/README.md): a strain-wave gear's three-segment curve
    # (T1 <= T2, K1, K2, K3) or a planetary gear's single rigidity, and its backlash
    torsion_t1_nm: float | None = None
    torsion_t2_nm: float | None = None
    torsion_k1_nm_rad: float | None = None
    torsion_k2_nm_rad: float | None = None
    torsion_k3_nm_rad: float | None = None
    torsional_rigidity_nm_rad: float | None = None
    backlash_rad: float | None = None
    tilting_stiffness_nm_rad: float | None = None

    @property
    def torsion_curve(self) -> tuple[float, float, float, float, float] | None:
        """(T1, T2, K1, K2, K3): twist T/K1 up to T1, then slope 1/K2 up to T2, then 1/K3; a
        single rigidity K is (0, 0, K, K, K). None when the catalog has no stiffness."""
        if self.torsion_k1_nm_rad is not None:
            return (self.torsion_t1_nm, self.torsion_t2_nm, self.torsion_k1_nm_rad,
                    self.torsion_k2_nm_rad, self.torsion_k3_nm_rad)
        k = self.torsional_rigidity_nm_rad
        return None if k is None else (0.0, 0.0, k, k, k)


@dataclass(frozen=True)
class LinearDrive:
    """A screw axis: joint force F needs motor torque F lead / (2 pi eta) when motoring."""

    name: str
    type: LinearDriveType
    lead_m: float
    rated_force_n: float
    peak_force_n: float
    max_speed_m_s: float
    efficiency: float
    mass_kg: float
    inertia_kgm2: float
    source: str
    diameter_m: float | None = None      # body: diameter of the equivalent cylinder, length
    length_m: float | None = None        # along the joint axis
    estimated: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    axial_stiffness_n_m: float | None = None     # joint force per joint travel, N/m

    @property
    def ratio(self) -> float:
        """Motor angle per joint travel, rad/m."""
        return 2 * 3.141592653589793 / self.lead_m


@dataclass(frozen=True)
class Material:
    name: str
    density_kg_m3: float
    yield_strength_pa: float
    source: str
    youngs_modulus_pa: float | None = None
    shear_modulus_pa: float | None = None


@dataclass(frozen=True)
class TubeSet:
    outer_diameters_m: tuple[float, ...]
    wall_thicknesses_m: tuple[float, ...]
    materials: tuple[Material, ...]

    def material(self, name: str) -> Material:
        for m in self.materials:
            if m.name == name:
                return m
        raise KeyError(name)


@dataclass(frozen=True)
class Catalogs:
    motors: tuple[Motor, ...]
    gears: tuple[Gear, ...]
    linear_drives: tuple[LinearDrive, ...]
    tubes: TubeSet
    origin: dict = field(default_factory=dict, compare=False, hash=False)

    def subset(self, motors=None, gears=None, linear_drives=None, outer_diameters_m=None,
               wall_thicknesses_m=None) -> "Catalogs":
        """A smaller catalog: entries chosen by name (tube sizes by value)."""
        def pick(items, names):
            if names is None:
                return items
            by_name = {x.name: x for x in items}
            return tuple(by_name[n] for n in names)
        tubes = TubeSet(tuple(outer_diameters_m or self.tubes.outer_diameters_m),
                        tuple(wall_thicknesses_m or self.tubes.wall_thicknesses_m),
                        self.tubes.materials)
        return Catalogs(pick(self.motors, motors), pick(self.gears, gears),
                        pick(self.linear_drives, linear_drives), tubes, self.origin)
