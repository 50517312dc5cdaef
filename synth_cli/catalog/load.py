"""Loading and validating catalog files (YAML).

Each value is ``"<number> <unit>"`` (plain numbers for ratio and efficiency) or a mapping
``{value: ..., estimate: reason}`` / ``{value: ..., derived: rule}`` / ``{value: ..., source:
...}``. Unknown keys, missing required fields, wrong units, non-positive values, efficiencies
outside (0, 1], peaks below ratings and duplicate names are a CatalogError naming the file, the
entry and the field. Entries are sorted by size (so neighbouring gene values are similar parts).

A process keeps what it loaded (the records are frozen), keyed by the file's path and the
sha256 of its bytes: a worker parses each catalog once, not once per structure (PyYAML took
0.1-0.2 s of CPU per structure for the default catalogs), and an edited file is read again.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path


from ..errors import CatalogError, did_you_mean
from ..yamlsafe import load_yaml
from .schema import (Catalogs, Gear, GearType, LinearDrive, LinearDriveType, Material, Motor,
                     TubeSet)
from .units import UnitError, parse_quantity

DEFAULT_DIR = Path(__file__).resolve().parents[2] / "catalogs"

# yaml key -> (dataclass field, kind, required)
MOTOR_FIELDS = {
    "rated_torque": ("rated_torque_nm", "torque", True),
    "peak_torque": ("peak_torque_nm", "torque", True),
    "max_speed": ("max_speed_rad_s", "speed", True),
    "rotor_inertia": ("rotor_inertia_kgm2", "inertia", True),
    "mass": ("mass_kg", "mass", True),
    "rated_speed": ("rated_speed_rad_s", "speed", False),
    "diameter": ("diameter_m", "length", False),
    "length": ("length_m", "length", False),
}
GEAR_FIELDS = {
    "ratio": ("ratio", "ratio", True),
    "rated_torque": ("rated_torque_nm", "torque", True),
    "repeated_peak_torque": ("repeated_peak_torque_nm", "torque", True),
    "momentary_peak_torque": ("momentary_peak_torque_nm", "torque", True),
    "torsion_t1": ("torsion_t1_nm", "torque", False),
    "torsion_t2": ("torsion_t2_nm", "torque", False),
    "torsion_k1": ("torsion_k1_nm_rad", "torsional_stiffness", False),
    "torsion_k2": ("torsion_k2_nm_rad", "torsional_stiffness", False),
    "torsion_k3": ("torsion_k3_nm_rad", "torsional_stiffness", False),
    "torsional_rigidity": ("torsional_rigidity_nm_rad", "torsional_stiffness", False),
    "backlash": ("backlash_rad", "angle", False),
    "tilting_stiffness": ("tilting_stiffness_nm_rad", "torsional_stiffness", False),
    "max_input_speed": ("max_input_speed_rad_s", "speed", True),
    "input_inertia": ("input_inertia_kgm2", "inertia", True),
    "efficiency": ("efficiency", "efficiency", True),
    "mass": ("mass_kg", "mass", True),
    "diameter": ("diameter_m", "length", False),
    "length": ("length_m", "length", False),
}
LINEAR_FIELDS = {
    "lead": ("lead_m", "length", True),
    "axial_stiffness": ("axial_stiffness_n_m", "linear_stiffness", False),
    "rated_force": ("rated_force_n", "force", True),
    "peak_force": ("peak_force_n", "force", True),
    "max_speed": ("max_speed_m_s", "linear_speed", True),
    "efficiency": ("efficiency", "efficiency", True),
    "mass": ("mass_kg", "mass", True),
    "inertia": ("inertia_kgm2", "inertia", True),
    "diameter": ("diameter_m", "length", False),
    "length": ("length_m", "length", False),
}
MATERIAL_FIELDS = {
    "density": ("density_kg_m3", "density", True),
    "yield_strength": ("yield_strength_pa", "stress", True),
    "youngs_modulus": ("youngs_modulus_pa", "stress", False),
    "shear_modulus": ("shear_modulus_pa", "stress", False),
}
_TEXT = {"name", "vendor", "source", "notes", "type"}
_PROVENANCE = ("estimate", "derived", "source")
# (larger, smaller): the first must not be below the second
_ORDER = {"motor": [("peak_torque_nm", "rated_torque_nm")],
          "gear": [("repeated_peak_torque_nm", "rated_torque_nm"),
                   ("momentary_peak_torque_nm", "repeated_peak_torque_nm")],
          "linear drive": [("peak_force_n", "rated_force_n")]}


_LOADED: dict[tuple[str, str, str], object] = {}
_MAX_LOADED = 32


def _memo(loader):
    """`loader(path)` once per (path, contents) in this process; errors are not kept."""
    @functools.wraps(loader)
    def load(path):
        path = Path(path)
        try:
            digest = hashlib.sha256(path.read_bytes()).hexdigest()
        except OSError:
            return loader(path)  # raises the loader's own one-line error
        key = (loader.__name__, str(path), digest)
        if key not in _LOADED:
            if len(_LOADED) >= _MAX_LOADED:
                _LOADED.pop(next(iter(_LOADED)))
            _LOADED[key] = loader(path)
        return _LOADED[key]
    return load


def _read(path: Path, key: str) -> list:
    data = load_yaml(path, CatalogError)
    wanted = "materials" if key == "*" else key
    if not isinstance(data, dict) or wanted not in data:
        raise CatalogError(f"{path}: expected a mapping with the key '{wanted}'")
    return data[key] if key != "*" else data


def _value(raw, kind: str, where: str):
    """-> (SI value, provenance note or None)."""
    note = None
    if isinstance(raw, dict):
        unknown = set(raw) - {"value", *_PROVENANCE}
        if "value" not in raw or unknown:
            raise CatalogError(f"{where}: a mapping needs 'value' and one of "
                               f"{', '.join(_PROVENANCE)}"
                               + (f" (unknown keys {sorted(unknown)})" if unknown else ""))
        for k in _PROVENANCE:
            if k in raw:
                note = (k, str(raw[k]))
        raw = raw["value"]
    try:
        x = parse_quantity(raw, kind)
    except UnitError as exc:
        raise CatalogError(f"{where}: {exc}") from None
    if x <= 0:
        raise CatalogError(f"{where}: must be positive, got {raw!r}")
    if kind == "efficiency" and x > 1:
        raise CatalogError(f"{where}: an efficiency must be at most 1 (or 100 %), got {raw!r}")
    return x, note


def _record(entry, fields, path: Path, what: str, index: int) -> dict:
    if not isinstance(entry, dict):
        raise CatalogError(f"{path}: {what} #{index + 1}: expected a mapping")
    name = entry.get("name")
    label = f"{path}: {what} {name!r}" if name else f"{path}: {what} #{index + 1}"
    if not isinstance(name, str) or not name.strip():
        raise CatalogError(f"{label}: field 'name': required (a non-empty string)")
    unknown = set(entry) - set(fields) - _TEXT
    if unknown:
        first = sorted(unknown)[0]
        raise CatalogError(f"{label}: unknown field(s) {', '.join(sorted(unknown))}"
                           f"{did_you_mean(first, [*fields, *_TEXT])}")
    if not str(entry.get("source", "")).strip():
        raise CatalogError(f"{label}: field 'source': required (every entry names its source)")
    out = {"name": name.strip(), "source": str(entry["source"]).strip()}
    estimated, notes = [], []
    if entry.get("notes"):
        notes.append(str(entry["notes"]))
    for key, (attr, kind, required) in fields.items():
        if entry.get(key) is None:
            if required:
                raise CatalogError(f"{label}: field '{key}': required")
            continue
        out[attr], note = _value(entry[key], kind, f"{label}: field '{key}'")
        if note and note[0] == "estimate":
            estimated.append(attr)
        if note and note[0] != "source":
            notes.append(f"{key}: {note[0]}: {note[1]}")
    for big, small in _ORDER.get(what, []):
        if out[big] < out[small]:
            raise CatalogError(f"{label}: field '{big}' ({out[big]:g}) is below "
                               f"'{small}' ({out[small]:g})")
    if what == "gear":
        _check_torsion(out, label)
    out["_estimated"], out["_notes"] = tuple(estimated), tuple(notes)
    out["_label"] = label
    return out


_CURVE = ("torsion_t1", "torsion_t2", "torsion_k1", "torsion_k2", "torsion_k3")


def _check_torsion(out: dict, label: str) -> None:
    """A gear's stiffness is either the whole three-segment curve (T1 <= T2) or one rigidity."""
    have = [k for k in _CURVE if GEAR_FIELDS[k][0] in out]
    if have and len(have) < len(_CURVE):
        missing = [k for k in _CURVE if k not in have]
        raise CatalogError(f"{label}: field '{missing[0]}': required with {', '.join(have)} "
                           f"(the curve needs {', '.join(_CURVE)})")
    if have and "torsional_rigidity_nm_rad" in out:
        raise CatalogError(f"{label}: field 'torsional_rigidity': give either it or the "
                           f"torsion_t1..k3 curve, not both")
    if have and out["torsion_t1_nm"] > out["torsion_t2_nm"]:
        raise CatalogError(f"{label}: field 'torsion_t1' ({out['torsion_t1_nm']:g} N m) is above "
                           f"'torsion_t2' ({out['torsion_t2_nm']:g} N m)")


def _enum(cls, entry, label):
    try:
        return cls(entry.get("type"))
    except ValueError:
        raise CatalogError(f"{label}: field 'type': {entry.get('type')!r} is not one of "
                           f"{', '.join(t.value for t in cls)}") from None


def _unique(items, path, what):
    seen = set()
    for x in items:
        if x.name in seen:
            raise CatalogError(f"{path}: {what} {x.name!r}: duplicate name")
        seen.add(x.name)
    return items


@_memo
def load_motors(path) -> tuple[Motor, ...]:
    path = Path(path)
    out = []
    for i, e in enumerate(_list(_read(path, "motors"), path, "motors")):
        r = _record(e, MOTOR_FIELDS, path, "motor", i)
        out.append(Motor(vendor=str(e.get("vendor", "")), estimated=r.pop("_estimated"),
                         notes=r.pop("_notes"), **_strip(r)))
    return _unique(tuple(sorted(out, key=lambda m: (m.rated_torque_nm, m.mass_kg))), path, "motor")


@_memo
def load_gears(path) -> tuple[Gear, ...]:
    path = Path(path)
    out = []
    for i, e in enumerate(_list(_read(path, "gears"), path, "gears")):
        r = _record(e, GEAR_FIELDS, path, "gear", i)
        out.append(Gear(type=_enum(GearType, e, r["_label"]), estimated=r.pop("_estimated"),
                        notes=r.pop("_notes"), **_strip(r)))
    key = lambda g: (g.rated_torque_nm, g.ratio, g.mass_kg)  # noqa: E731
    return _unique(tuple(sorted(out, key=key)), path, "gear")


@_memo
def load_linear_drives(path) -> tuple[LinearDrive, ...]:
    path = Path(path)
    out = []
    for i, e in enumerate(_list(_read(path, "linear_drives"), path, "linear_drives")):
        r = _record(e, LINEAR_FIELDS, path, "linear drive", i)
        out.append(LinearDrive(type=_enum(LinearDriveType, e, r["_label"]),
                               estimated=r.pop("_estimated"), notes=r.pop("_notes"), **_strip(r)))
    key = lambda d: (d.rated_force_n / d.ratio, d.mass_kg)  # noqa: E731
    return _unique(tuple(sorted(out, key=key)), path, "linear drive")


@_memo
def load_tubes(path) -> TubeSet:
    path = Path(path)
    data = _read(path, "*")
    allowed = ("outer_diameters", "wall_thicknesses", "materials")
    unknown = set(data) - set(allowed)
    if unknown:
        first = sorted(unknown)[0]
        raise CatalogError(f"{path}: unknown key(s) {', '.join(sorted(unknown))}"
                           f"{did_you_mean(first, allowed)}")
    sizes = {}
    for key in ("outer_diameters", "wall_thicknesses"):
        raw = data.get(key)
        if not isinstance(raw, list) or not raw:
            raise CatalogError(f"{path}: key '{key}': required (a non-empty list of lengths)")
        vals = [_value(v, "length", f"{path}: key '{key}' item {k + 1}")[0]
                for k, v in enumerate(raw)]
        if len(set(vals)) != len(vals):
            raise CatalogError(f"{path}: key '{key}': duplicate sizes")
        sizes[key] = tuple(sorted(vals))
    if max(sizes["wall_thicknesses"]) >= min(sizes["outer_diameters"]) / 2:
        raise CatalogError(f"{path}: key 'wall_thicknesses': the thickest wall must be below half "
                           f"the smallest outer diameter")
    mats = []
    for i, e in enumerate(_list(data["materials"], path, "materials")):
        r = _record(e, MATERIAL_FIELDS, path, "material", i)
        for k in ("_estimated", "_notes", "_label"):
            r.pop(k)
        mats.append(Material(**r))
    return TubeSet(sizes["outer_diameters"], sizes["wall_thicknesses"],
                   _unique(tuple(mats), path, "material"))


def load_catalogs(directory=None) -> Catalogs:
    """motors.yaml, gears.yaml, linear_drives.yaml and tubes.yaml from `directory`
    (default: the catalogs/ folder of the source tree)."""
    d = Path(directory) if directory is not None else DEFAULT_DIR
    files = {k: d / f"{k}.yaml" for k in ("motors", "gears", "linear_drives", "tubes")}
    return Catalogs(motors=load_motors(files["motors"]), gears=load_gears(files["gears"]),
                    linear_drives=load_linear_drives(files["linear_drives"]),
                    tubes=load_tubes(files["tubes"]),
                    origin={k: str(v) for k, v in files.items()})


def _list(x, path, key):
    if not isinstance(x, list) or not x:
        raise CatalogError(f"{path}: key '{key}': expected a non-empty list of entries")
    return x


def _strip(r: dict) -> dict:
    return {k: v for k, v in r.items() if not k.startswith("_")}
