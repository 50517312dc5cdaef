"""Quantities with units, as written in catalog files: ``"55.3 mNm"``, ``"2940 rpm"``.

`parse_quantity(text, kind)` returns the value in SI units; the unit must be one of those
allowed for the kind of quantity. Dimensionless kinds (ratio, efficiency) take plain numbers
(efficiency also ``"97 %"``).
"""

from __future__ import annotations

import math
import re

_RPM = 2 * math.pi / 60
_ARCMIN = math.pi / 10800
UNITS: dict[str, dict[str, float]] = {
    "torque": {"N m": 1.0, "Nm": 1.0, "mNm": 1e-3, "mN m": 1e-3},
    "speed": {"rpm": _RPM, "1/min": _RPM, "min^-1": _RPM, "rad/s": 1.0},
    "inertia": {"kg m^2": 1.0, "kgm^2": 1.0, "kg cm^2": 1e-4, "kgcm^2": 1e-4,
                "g cm^2": 1e-7, "gcm^2": 1e-7},
    "mass": {"kg": 1.0, "g": 1e-3},
    "length": {"m": 1.0, "mm": 1e-3},
    "force": {"N": 1.0, "kN": 1e3},
    "linear_speed": {"m/s": 1.0, "mm/s": 1e-3},
    "density": {"kg/m^3": 1.0, "g/cm^3": 1e3},
    "stress": {"Pa": 1.0, "MPa": 1e6, "GPa": 1e9, "N/mm^2": 1e6},
    "angle": {"rad": 1.0, "mrad": 1e-3, "arcmin": _ARCMIN, "arcsec": _ARCMIN / 60,
              "deg": math.pi / 180},
    "torsional_stiffness": {"Nm/rad": 1.0, "N m/rad": 1.0, "Nm/arcmin": 1 / _ARCMIN,
                            "N m/arcmin": 1 / _ARCMIN},
    "linear_stiffness": {"N/m": 1.0, "N/mm": 1e3, "N/um": 1e6},
}
DIMENSIONLESS = ("ratio", "efficiency")
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


class UnitError(ValueError):
    """A value without a unit, with a unit of the wrong kind, or not a number."""


def parse_quantity(value, kind: str) -> float:
    if isinstance(value, bool):
        raise UnitError(f"expected a {kind}, got {value!r}")
    if kind in DIMENSIONLESS:
        if isinstance(value, (int, float)):
            return _finite(float(value))
        m = _QUANTITY.match(str(value))
        if kind == "efficiency" and m and m.group(2) == "%":
            return _finite(float(m.group(1)) / 100)
        if m and m.group(2) == "":
            return _finite(float(m.group(1)))
        raise UnitError(f"expected a plain number for the {kind}, got {value!r}")
    allowed = UNITS[kind]
    if isinstance(value, (int, float)):
        raise UnitError(f"{value!r} has no unit; write it as '<number> <unit>' with a {kind} "
                        f"unit ({', '.join(allowed)})")
    m = _QUANTITY.match(str(value))
    if not m:
        raise UnitError(f"{value!r} is not '<number> <unit>'")
    unit = m.group(2)
    if unit not in allowed:
        raise UnitError(f"unit {unit!r} is not a {kind} unit ({', '.join(allowed)})")
    return _finite(float(m.group(1)) * allowed[unit])


def _finite(x: float) -> float:
    if not math.isfinite(x):
        raise UnitError(f"{x!r} is not finite")
    return x
