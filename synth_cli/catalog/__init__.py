"""Catalogs of motors, gears, linear drives and link tubes: schema, units, loading."""

from .schema import (Catalogs, Gear, GearType, LinearDrive, LinearDriveType, Material, Motor,
                     TubeSet)
from .load import (DEFAULT_DIR, load_catalogs, load_gears, load_linear_drives, load_motors,
                   load_tubes)
from .units import parse_quantity

__all__ = ["Catalogs", "Gear", "GearType", "LinearDrive", "LinearDriveType", "Material", "Motor",
           "TubeSet", "DEFAULT_DIR", "load_catalogs", "load_gears", "load_linear_drives",
           "load_motors", "load_tubes", "parse_quantity"]
