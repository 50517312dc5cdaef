"""Catalog stiffness data: gear torque-twist curves, planetary rigidity and backlash, linear-drive
axial stiffness, shear moduli; bad values are one-line CatalogErrors."""

from __future__ import annotations

import math
import textwrap

import pytest

from synth_cli.catalog import GearType, load_catalogs, load_gears, parse_quantity
from synth_cli.errors import CatalogError

ARCMIN = math.pi / 10800


@pytest.fixture(scope="module")
def cat():
    return load_catalogs()


def test_every_shipped_part_has_stiffness(cat):
    for g in cat.gears:
        t1, t2, k1, k2, k3 = g.torsion_curve
        assert 0 <= t1 <= t2 and 0 < k1 <= k2 <= k3, g.name
        assert (g.backlash_rad is not None) == (g.type is GearType.PLANETARY)
    for d in cat.linear_drives:
        assert d.axial_stiffness_n_m > 0 and "axial_stiffness_n_m" in d.estimated
    for m in cat.tubes.materials:
        assert 0.3 < m.shear_modulus_pa / m.youngs_modulus_pa < 0.4


def test_stiffness_values_from_the_reference_tables(cat):
    g = {x.name: x for x in cat.gears}
    # HD LLC size 20, ratio >= 80: T1 7, T2 25 Nm, K 1.6 / 2.5 / 2.9 x 1e4 Nm/rad
    assert g["Harmonic Drive CSG-20-100"].torsion_curve == (7.0, 25.0, 1.6e4, 2.5e4, 2.9e4)
    assert g["Harmonic Drive SHG-32-50"].torsion_curve == (29.0, 108.0, 5.4e4, 7.8e4, 9.8e4)
    tp = g["Beckhoff TP010 MF i=8"]
    assert tp.torsion_curve[2] == pytest.approx(23 / ARCMIN)     # Ct21 23 Nm/arcmin
    assert tp.backlash_rad == pytest.approx(3 * ARCMIN)
    assert g["Harmonic Drive SHG-25-80"].tilting_stiffness_nm_rad == pytest.approx(114 / ARCMIN)


@pytest.mark.parametrize("text,kind,si", [("1 Nm/arcmin", "torsional_stiffness", 3437.7468),
                                          ("7 arcsec", "angle", 7 * math.pi / 648000),
                                          ("50 N/um", "linear_stiffness", 5e7)])
def test_stiffness_units(text, kind, si):
    assert parse_quantity(text, kind) == pytest.approx(si)


ENTRY = textwrap.dedent("""\
  - name: G1
    type: strain-wave
    ratio: 50
    rated_torque: 10 N m
    repeated_peak_torque: 20 N m
    momentary_peak_torque: 40 N m
    max_input_speed: 5000 rpm
    input_inertia: 1 kg cm^2
    efficiency: 0.8
    mass: 1 kg
    source: sheet
""")


@pytest.mark.parametrize("extra,match", [
    ("torsion_t1: 9 N m\ntorsion_t2: 7 N m\ntorsion_k1: 1e4 Nm/rad\ntorsion_k2: 2e4 Nm/rad\n"
     "torsion_k3: 3e4 Nm/rad", r"field 'torsion_t1' \(9 N m\) is above 'torsion_t2'"),
    ("torsion_t1: 2 N m\ntorsion_t2: 7 N m\ntorsion_k1: -1e4 Nm/rad\ntorsion_k2: 2e4 Nm/rad\n"
     "torsion_k3: 3e4 Nm/rad", r"field 'torsion_k1': must be positive"),
    ("torsion_t1: 2 N m\ntorsion_t2: 7 N m\ntorsion_k1: 1e4 Nm/rad",
     r"field 'torsion_k2': required with"),
    ("torsional_rigidity: 1e4 N m", r"field 'torsional_rigidity': unit 'N m' is not a "
                                    r"torsional_stiffness unit"),
    ("torsional_rigidity: 0 Nm/arcmin", r"must be positive"),
    ("backlash: -2 arcmin", r"field 'backlash': must be positive"),
    ("torsional_rigidity: 10 Nm/arcmin\ntorsion_t1: 2 N m\ntorsion_t2: 7 N m\n"
     "torsion_k1: 1e4 Nm/rad\ntorsion_k2: 2e4 Nm/rad\ntorsion_k3: 3e4 Nm/rad", "not both"),
])
def test_bad_stiffness_entries(tmp_path, extra, match):
    path = tmp_path / "gears.yaml"
    path.write_text("gears:\n" + ENTRY + textwrap.indent(extra, "  ") + "\n")
    with pytest.raises(CatalogError, match=match) as err:
        load_gears(path)
    assert str(path) in str(err.value) and "'G1'" in str(err.value)
    assert "\n" not in str(err.value)
