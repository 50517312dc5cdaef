"""Catalog files: the shipped data load with sources and SI values; bad input is a one-line
CatalogError naming the file, the entry and the field."""

from __future__ import annotations

import math
import textwrap

import pytest

from synth_cli.catalog import (GearType, load_catalogs, load_gears, load_motors, load_tubes,
                               parse_quantity)
from synth_cli.catalog.units import UnitError
from synth_cli.errors import CatalogError


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def test_shipped_catalogs_span_the_range(cat):
    assert len(cat.motors) >= 15 and len(cat.gears) >= 20 and len(cat.linear_drives) >= 4
    assert {g.type for g in cat.gears} == {GearType.STRAIN_WAVE, GearType.PLANETARY}
    for part in (*cat.motors, *cat.gears, *cat.linear_drives, *cat.tubes.materials):
        assert part.source.strip()
    torques = [m.rated_torque_nm for m in cat.motors]
    assert min(torques) < 0.1 and max(torques) > 20          # small SCARA axes to a 6-axis arm
    assert torques == sorted(torques)                       # sorted by size for the GA


def test_values_are_converted_to_si(cat):
    by = {m.name: m for m in cat.motors}
    m = by["maxon EC 45 flat 30 W 24 V (339281)"]
    assert m.rated_torque_nm == pytest.approx(0.0553)
    assert m.rated_speed_rad_s == pytest.approx(2940 * 2 * math.pi / 60)
    assert m.rotor_inertia_kgm2 == pytest.approx(9.25e-6)
    assert "peak_torque_nm" in m.estimated and "mass_kg" not in m.estimated
    g = {g.name: g for g in cat.gears}
    tp = g["Beckhoff TP004 MF i=4"]
    assert (tp.input_inertia_kgm2, tp.efficiency) == (pytest.approx(0.25e-4), pytest.approx(0.97))
    assert set(tp.estimated) == {"diameter_m", "length_m"}     # no housing size printed
    hd = g["Harmonic Drive CSG-20-100"]
    assert (hd.rated_torque_nm, hd.repeated_peak_torque_nm, hd.ratio) == (52, 107, 100)
    assert "efficiency" in hd.estimated                       # no efficiency in the source
    ld = {d.name: d for d in cat.linear_drives}["HIWIN KK6005P rail 150"]
    assert ld.ratio == pytest.approx(2 * math.pi / 0.005) and ld.max_speed_m_s == 0.55
    assert cat.tubes.material("Al 6061-T6").yield_strength_pa == 276e6


@pytest.mark.parametrize("text,kind,si", [("55.3 mNm", "torque", 0.0553),
                                          ("135 g cm^2", "inertia", 1.35e-5),
                                          ("8000 rpm", "speed", 8000 * math.pi / 30),
                                          ("97 %", "efficiency", 0.97), (50, "ratio", 50.0),
                                          ("2.7 g/cm^3", "density", 2700.0)])
def test_units(text, kind, si):
    assert parse_quantity(text, kind) == pytest.approx(si)


@pytest.mark.parametrize("text,kind", [("55 rpm", "torque"), (5, "torque"), ("x Nm", "torque"),
                                       ("5 Nm", "ratio")])
def test_bad_units(text, kind):
    with pytest.raises(UnitError):
        parse_quantity(text, kind)


GOOD_MOTOR = dict(name="M1", vendor="v", source="sheet", rated_torque="1 N m",
                  peak_torque="3 N m", max_speed="3000 rpm", rotor_inertia="1 kg cm^2",
                  mass="1 kg")


def _motor_file(tmp_path, **changes):
    entry = {**GOOD_MOTOR, **changes}
    lines = ["motors:", "  - name: " + str(entry.pop("name"))]
    for k, v in entry.items():
        if v is not None:
            lines.append(f"    {k}: {v}")
    path = tmp_path / "motors.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_good_file_and_provenance(tmp_path):
    path = _motor_file(tmp_path, mass='{value: 1.2 kg, estimate: "not printed"}')
    (m,) = load_motors(path)
    assert m.mass_kg == 1.2 and m.estimated == ("mass_kg",)


@pytest.mark.parametrize("change,field,problem", [
    (dict(mass=None), "mass", "required"),
    (dict(rated_torque="1 rpm"), "rated_torque", "not a torque unit"),
    (dict(rated_torque="1.5"), "rated_torque", "no unit"),
    (dict(mass="-1 kg"), "mass", "positive"),
    (dict(peak_torque="0.5 N m"), "peak_torque", "below"),
    (dict(colour="red"), "colour", "unknown field"),
    (dict(source=None), "source", "required"),
    (dict(mass="{value: 1 kg, guess: x}"), "mass", "unknown keys"),
])
def test_bad_motor_entries_name_file_entry_and_field(tmp_path, change, field, problem):
    path = _motor_file(tmp_path, **change)
    with pytest.raises(CatalogError) as err:
        load_motors(path)
    msg = str(err.value)
    assert str(path) in msg and "'M1'" in msg and field in msg and problem in msg
    assert "\n" not in msg


def test_bad_gear_type_efficiency_and_duplicates(tmp_path):
    entry = textwrap.dedent("""\
      - name: G1
        type: {type}
        ratio: 50
        rated_torque: 10 N m
        repeated_peak_torque: 20 N m
        momentary_peak_torque: 40 N m
        max_input_speed: 5000 rpm
        input_inertia: 1 kg cm^2
        efficiency: {eta}
        mass: 1 kg
        source: sheet
    """)
    path = tmp_path / "gears.yaml"
    path.write_text("gears:\n" + entry.format(type="cycloid", eta="0.8"))
    with pytest.raises(CatalogError, match=r"gear 'G1': field 'type'"):
        load_gears(path)
    path.write_text("gears:\n" + entry.format(type="planetary", eta="120 %"))
    with pytest.raises(CatalogError, match=r"field 'efficiency': an efficiency must be at most 1"):
        load_gears(path)
    path.write_text("gears:\n" + entry.format(type="planetary", eta="0.9") * 2)
    with pytest.raises(CatalogError, match="duplicate name"):
        load_gears(path)


def test_bad_files(tmp_path):
    path = tmp_path / "motors.yaml"
    path.write_text("motors: [unclosed\n")
    with pytest.raises(CatalogError, match="invalid YAML"):
        load_motors(path)
    with pytest.raises(CatalogError, match="cannot read"):
        load_motors(tmp_path / "missing.yaml")
    tubes = tmp_path / "tubes.yaml"
    tubes.write_text("outer_diameters: [10 mm]\nwall_thicknesses: [5 mm]\nmaterials:\n"
                     "  - {name: A, density: 2700 kg/m^3, yield_strength: 276 MPa, source: s}\n")
    with pytest.raises(CatalogError, match="wall_thicknesses"):
        load_tubes(tubes)


def test_every_shipped_drive_part_has_a_housing_size_and_the_estimates_follow_the_rule(cat):
    """Each entry names diameter and length; an estimated length or diameter is the documented
    housing rule of its mass (to the 0.1 mm the files are rounded to)."""
    import math

    from synth_cli.catalog.housing import HOUSING_DENSITY_KG_M3, housing_size
    parts = [("motor", m) for m in cat.motors] + [(g.type.value, g) for g in cat.gears] + \
        [("linear drive", d) for d in cat.linear_drives]
    for kind, p in parts:
        assert p.diameter_m is not None and p.length_m is not None, p.name
        assert 0.01 < p.diameter_m < 0.3 and 0.01 < p.length_m < 0.4, p.name
        if "MegaFlux" in p.name or "EC-i" in p.name:
            continue                      # sizes from the part number, length by the rule
        d_rule, l_rule = housing_size(p.mass_kg, kind,
                                      p.diameter_m if "diameter_m" not in p.estimated else None,
                                      p.length_m if "length_m" not in p.estimated else None)
        assert p.diameter_m == pytest.approx(d_rule, abs=6e-5), p.name
        assert p.length_m == pytest.approx(l_rule, abs=6e-5), p.name
        if kind != "linear drive" and not set(p.estimated) >= {"diameter_m"}:
            continue
        vol = math.pi * p.diameter_m**2 / 4 * p.length_m
        assert p.mass_kg / vol == pytest.approx(HOUSING_DENSITY_KG_M3, rel=0.01), p.name
    ec45 = next(m for m in cat.motors if m.name.startswith("maxon EC 45 flat 30 W"))
    assert ec45.diameter_m == pytest.approx(0.0429) and "diameter_m" not in ec45.estimated
    assert "length_m" in ec45.estimated


def test_housing_size_is_filled_by_the_rule_when_a_file_leaves_it_out(tmp_path):
    from synth_cli.catalog.housing import housing_of
    (m,) = load_motors(_motor_file(tmp_path))
    assert m.diameter_m is None and m.estimated == ()
    d, length = housing_of(m)
    assert length == pytest.approx(2 * d)
    assert 4000 * 3.141592653589793 * d**2 / 4 * length == pytest.approx(1.0)


@pytest.mark.parametrize("value,problem", [("40 kg", "not a length unit"), ("-4 mm", "positive"),
                                           ("40", "no unit")])
def test_bad_housing_size_names_file_entry_and_field(tmp_path, value, problem):
    path = _motor_file(tmp_path, length=value)
    with pytest.raises(CatalogError) as err:
        load_motors(path)
    msg = str(err.value)
    assert str(path) in msg and "'M1'" in msg and "length" in msg and problem in msg
