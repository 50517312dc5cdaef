"""Every name of the results file in one place, and the (de)serialization of one structure.

See docs/results-format.md for the documented layout.
"""

from __future__ import annotations

import hashlib
import json

import h5py
import numpy as np

from .accuracy import ACCURACY, accuracy_digest, read_accuracy, write_accuracy
from .pareto import front_digest, read_front, write_front
from .record import Status, StructureResult

FORMAT = "synth-results"
FORMAT_VERSION = 1

STRUCTURES = "structures"
RANKING = "ranking"
TRAJECTORY = "trajectory"
TASK = "task"
GRAVITY = "gravity"
PARETO = "pareto"          # structures/<name>/pareto/ and the global front at the root

STR = h5py.string_dtype()

_ARRAYS = {  # dataset path inside a structure group -> StructureResult attribute
    "kinematics/rho": "rho",
    "kinematics/base": "base",
    "kinematics/ee": "ee",
    "kinematics/q": "q",
    "kinematics/qd": "qd",
    "kinematics/qdd": "qdd",
    "design/delta": "delta",
    "design/rotor_inertia": "rotor_inertia_kgm2",
    "dynamics/tau": "tau",
    "clearance/min": "clearance_min_m",
    "clearance/sample": "clearance_sample",
}
BODIES = "bodies"  # structure attribute (JSON list) and root attribute ENVIRONMENT (JSON)
ENVIRONMENT = "environment"
# tables of one group each: prefix in the checksum -> (group path, StructureResult attribute)
_TABLES = {"margins": ("margins", "margins"), "limits": ("design/limits", "limits"),
           "tubes": ("design/tubes", "tubes"), "drives": ("design/drives", "drives"),
           "mass": ("design/mass", "mass_breakdown")}
_COMPRESS = dict(compression="gzip", compression_opts=4, shuffle=True)


def _dataset(group: h5py.Group, path: str, data) -> None:
    data = np.asarray(data)
    kw = _COMPRESS if data.size > 256 else {}
    group.create_dataset(path, data=data, **kw)


def checksum(result: StructureResult) -> str:
    """sha256 over the arrays and the scalar fields, stored as an attribute and re-checked."""
    h = hashlib.sha256()
    h.update(json.dumps([result.name, result.status.value, result.message, result.chain,
                         repr(float(result.objective)), list(result.motor), list(result.gear),
                         list(result.rho_names)]).encode())
    for path, attr in _ARRAYS.items():
        value = getattr(result, attr)
        if value is not None:
            h.update(path.encode())
            h.update(np.ascontiguousarray(value, dtype=np.float64).tobytes())
    for prefix, (_, attr) in _TABLES.items():
        table = getattr(result, attr)
        for key in sorted(table):
            h.update(f"{prefix}/{key}".encode())
            h.update(np.ascontiguousarray(table[key], dtype=np.float64).tobytes())
    if result.material:
        h.update(f"material/{result.material}".encode())
    if result.bodies:  # runs before bodies existed keep their checksums
        h.update(json.dumps([result.bodies, [list(p) for p in result.clearance_pairs]],
                            sort_keys=True).encode())
    if result.pareto is not None:  # only multi-objective runs: other checksums unchanged
        for part in front_digest(result.pareto):
            h.update(PARETO.encode())
            h.update(part)
    if result.accuracy is not None:  # only tasks with accuracy: other checksums unchanged
        for part in accuracy_digest(result.accuracy):
            h.update(ACCURACY.encode())
            h.update(part)
    return h.hexdigest()


def write_structure(group: h5py.Group, r: StructureResult) -> None:
    group.attrs["status"] = r.status.value
    group.attrs["message"] = r.message
    group.attrs["structure"] = json.dumps(r.structure)
    group.attrs["chain"] = json.dumps(r.chain)
    group.attrs["objective"] = float(r.objective)
    group.attrs["objectives"] = json.dumps({k: float(v) for k, v in r.objectives.items()})
    group.attrs["attempts"] = int(r.attempts)
    for stage, seconds in r.timings_s.items():
        group.attrs[f"time_{stage}_s"] = float(seconds)
    for path, attr in _ARRAYS.items():
        value = getattr(r, attr)
        if value is not None:
            _dataset(group, path, np.asarray(value, dtype=np.float64))
    if "kinematics/rho" in group:
        group["kinematics/rho"].attrs["names"] = json.dumps(list(r.rho_names))
    if r.motor:
        group.create_dataset("design/motor", data=np.array(r.motor, dtype=object), dtype=STR)
        group.create_dataset("design/gear", data=np.array(r.gear, dtype=object), dtype=STR)
    if np.isfinite(r.objective) and r.status is Status.OK:
        group.create_dataset("design/objective", data=float(r.objective))
    for path, attr in _TABLES.values():
        for key, value in getattr(r, attr).items():
            _dataset(group, f"{path}/{key}", np.asarray(value, dtype=np.float64))
    if r.material:
        group.require_group("design/tubes").attrs["material"] = r.material
    if r.pareto is not None:
        write_front(group.create_group(PARETO), r.pareto)
    if r.bodies:
        group.attrs[BODIES] = json.dumps(r.bodies)
    if "clearance/min" in group:
        group["clearance/min"].attrs["pairs"] = json.dumps([list(p) for p in r.clearance_pairs])
    if r.accuracy is not None:
        write_accuracy(group.create_group(ACCURACY), r.accuracy)
    group.attrs["sha256"] = checksum(r)


def read_structure(group: h5py.Group, name: str) -> StructureResult:
    """Read one structure group; raises ValueError when its checksum does not match."""
    a = group.attrs
    r = StructureResult(name=name, status=Status(a["status"]), message=str(a["message"]),
                        structure=json.loads(a["structure"]),
                        chain=json.loads(a.get("chain", "{}")), objective=float(a["objective"]),
                        objectives=json.loads(a.get("objectives", "{}")),
                        attempts=int(a.get("attempts", 1)))
    r.timings_s = {k[5:-2]: float(v) for k, v in a.items()
                   if k.startswith("time_") and k.endswith("_s")}
    for path, attr in _ARRAYS.items():
        if path in group:
            setattr(r, attr, group[path][()])
    if "kinematics/rho" in group:
        r.rho_names = tuple(json.loads(group["kinematics/rho"].attrs["names"]))
    if "design/motor" in group:
        r.motor = tuple(_text(s) for s in group["design/motor"][()])
        r.gear = tuple(_text(s) for s in group["design/gear"][()])
    for path, attr in _TABLES.values():
        if path in group:
            setattr(r, attr, {k: group[path][k][()] for k in group[path]})
    r.mass_breakdown = {k: float(v) for k, v in r.mass_breakdown.items()}
    if "design/tubes" in group:
        r.material = str(group["design/tubes"].attrs.get("material", ""))
    if PARETO in group:
        r.pareto = read_front(group[PARETO])
    if BODIES in a:
        r.bodies = json.loads(a[BODIES])
    if "clearance/min" in group:
        r.clearance_pairs = tuple(tuple(p) for p in
                                  json.loads(group["clearance/min"].attrs["pairs"]))
    if ACCURACY in group:
        r.accuracy = read_accuracy(group[ACCURACY])
    if a.get("sha256") != checksum(r):
        raise ValueError(f"structure {name}: stored checksum does not match its data")
    return r


def _text(x) -> str:
    return x.decode() if isinstance(x, bytes) else str(x)
