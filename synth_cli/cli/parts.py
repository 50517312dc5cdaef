"""The parts of a stored design for `synth show --structure`: tubes per link, drive masses and
housing sizes per joint, and the mass breakdown (JSON form and text tables)."""

from __future__ import annotations

import math

import numpy as np


def parts_detail(r) -> dict:
    """{"links": [...], "drives": [...], "mass": {...}}; empty when the result has no parts
    (a file written before they were stored, or a structure without a design)."""
    if not r.tubes or not r.drives:
        return {}
    links = []
    for i, od in enumerate(np.ravel(r.tubes["outer_diameter_m"])):
        tube = None
        if math.isfinite(od):
            tube = {"outer_diameter_m": float(od), "wall_m": float(r.tubes["wall_m"][i]),
                    "length_m": float(r.tubes["length_m"][i]), "material": r.material,
                    "mass_kg": float(r.tubes["mass_kg"][i])}
        links.append({"link": i + 1, "tube": tube})
    drives = [{"joint": j + 1, **{k: float(v[j]) for k, v in r.drives.items()}}
              for j in range(len(np.ravel(r.drives["motor_mass_kg"])))]
    return {"links": links, "drives": drives, "mass": dict(r.mass_breakdown)}


def parts_tables(parts: dict) -> list[str]:
    """Text lines of the tubes, the drives' masses and housings and the mass breakdown of a
    `parts_detail` (or a detail dict that contains one)."""
    if "links" not in parts:
        return []
    lines = [f"  {'link':<6}{'tube: outer diameter x wall, length':<38}{'material':<14}"
             f"{'mass':>9}", "  " + "-" * 67]
    for link in parts["links"]:
        t = link["tube"]
        if t is None:
            lines.append(f"  {link['link']:<6}none (shorter than 1 mm)")
            continue
        size = (f"{1e3 * t['outer_diameter_m']:g} x {1e3 * t['wall_m']:g} mm, "
                f"{t['length_m']:.4f} m")
        lines.append(f"  {link['link']:<6}{size:<38}{t['material']:<14}"
                     f"{t['mass_kg']:7.3f} kg")
    lines += [f"  {'joint':<6}{'motor':>9}  {'housing D x L':>15}  {'transmission':>12}  "
              f"{'housing D x L':>15}", "  " + "-" * 67]
    for d in parts["drives"]:
        lines.append(
            f"  {d['joint']:<6}{d['motor_mass_kg']:6.3f} kg  "
            f"{_mm(d['motor_diameter_m'], d['motor_length_m']):>15}  "
            f"{d['transmission_mass_kg']:9.3f} kg  "
            f"{_mm(d['transmission_diameter_m'], d['transmission_length_m']):>15}")
    m = parts["mass"]
    lines.append(f"  mass: drives {m['drives_kg']:.3f} + tubes {m['tubes_kg']:.3f} + payload "
                 f"{m['payload_kg']:.3f} = {m['total_kg']:.3f} kg (the mass objective is "
                 f"drives + tubes = {m['drives_kg'] + m['tubes_kg']:.3f} kg)")
    return lines


def _mm(d: float, length: float) -> str:
    return f"{1e3 * d:.1f} x {1e3 * length:.1f} mm"
