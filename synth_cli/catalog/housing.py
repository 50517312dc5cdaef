"""Housing size of a drive part (motor, gear, linear drive) where the datasheet prints none.

A drive housing is modelled as a solid cylinder about the joint axis (see
`synth_cli.selection.space`). Where the source prints its diameter and length they are used as
printed; otherwise the missing one(s) follow one documented rule (catalogs/README.md): the
cylinder holds the catalog mass at the mean density `HOUSING_DENSITY_KG_M3`, with the
length/diameter ratio of its kind (`ASPECT`) when neither is printed. Such values are
estimates and are marked as such in the catalog files.
"""

from __future__ import annotations

import math

# mean density of a drive housing (steel and aluminium parts, copper, air gaps); a solid
# cylinder of this density and the catalog mass has about the outer size of the parts read
HOUSING_DENSITY_KG_M3 = 4000.0
# length / diameter of the cylinder when neither is printed
ASPECT = {"motor": 2.0, "frameless motor": 0.3, "strain-wave": 0.5, "planetary": 1.5,
          "linear drive": 3.0}


def housing_size(mass_kg: float, kind: str, diameter_m: float | None = None,
                 length_m: float | None = None) -> tuple[float, float]:
    """(diameter, length) in m: the printed values, the missing one(s) by the rule."""
    if diameter_m is not None and length_m is not None:
        return float(diameter_m), float(length_m)
    volume = mass_kg / HOUSING_DENSITY_KG_M3
    if diameter_m is not None:
        return float(diameter_m), volume / (math.pi * diameter_m**2 / 4)
    if length_m is not None:
        return math.sqrt(4 * volume / (math.pi * length_m)), float(length_m)
    aspect = ASPECT[kind]
    d = (4 * volume / (math.pi * aspect)) ** (1 / 3)
    return d, aspect * d


def housing_of(part) -> tuple[float, float]:
    """(diameter, length) in m of a Motor, Gear or LinearDrive record: as loaded from the
    catalog, the missing ones by `housing_size` for the part's kind."""
    kind = getattr(getattr(part, "type", None), "value", None)
    if kind not in ASPECT:
        kind = "linear drive" if hasattr(part, "lead_m") else "motor"
    return housing_size(part.mass_kg, kind, part.diameter_m, part.length_m)
