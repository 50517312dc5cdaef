"""The parts of one selected design, for the results: tubes per link, drives per joint, masses.

Every number comes from the design space that also assembles delta (`space.DesignSpace`), so
the stored parts rebuild the stored delta (tests/test_results_parts.py does it by hand).
"""

from __future__ import annotations

import numpy as np

from ..catalog.housing import housing_of
from ..chain import JointType
from .space import DesignSpace


def design_parts(space: DesignSpace, genome, payload_mass_kg: float) -> dict[str, dict]:
    """{"tubes": per link (n), "drives": per joint (n), "mass": breakdown} for one genome.

    tubes: outer_diameter_m, wall_m, length_m (NaN for a link without a tube), mass_kg (0);
    drives: motor_mass_kg, transmission_mass_kg (gear or linear drive) and the housing
    cylinders' motor_/transmission_ diameter_m and length_m; mass: drives_kg, tubes_kg,
    payload_kg, total_kg (= their sum; drives_kg + tubes_kg is the mass objective)."""
    x = np.asarray([genome], dtype=np.int64)
    n, cat = space.n, space.catalogs
    drives = space.drive_properties(x)
    tubes = space.tube_properties(x)
    t = {k: np.full(n, np.nan) for k in ("outer_diameter_m", "wall_m", "length_m")}
    t["mass_kg"] = np.zeros(n)
    for k, i in enumerate(space.tube_links):
        t["outer_diameter_m"][i] = 2 * tubes["R"][k, 0]
        t["wall_m"][i] = tubes["R"][k, 0] - tubes["r"][k, 0]
        t["length_m"][i] = space.geometry.tube_length(i)
        t["mass_kg"][i] = tubes["mass"][k, 0]
    d = {"motor_mass_kg": drives["motor_mass"][:, 0].copy(),
         "transmission_mass_kg": drives["transmission_mass"][:, 0].copy()}
    for k in ("motor_diameter_m", "motor_length_m", "transmission_diameter_m",
              "transmission_length_m"):
        d[k] = np.zeros(n)
    for j in range(n):
        motor = cat.motors[x[0, 2 * j]]
        trans = (cat.gears if space.types[j] is JointType.R else cat.linear_drives)[x[0, 2 * j + 1]]
        d["motor_diameter_m"][j], d["motor_length_m"][j] = housing_of(motor)
        d["transmission_diameter_m"][j], d["transmission_length_m"][j] = housing_of(trans)
    mass = {"drives_kg": float(drives["mass"][:, 0].sum()), "tubes_kg": float(t["mass_kg"].sum()),
            "payload_kg": float(payload_mass_kg)}
    mass["total_kg"] = mass["drives_kg"] + mass["tubes_kg"] + mass["payload_kg"]
    return {"tubes": t, "drives": d, "mass": mass}
