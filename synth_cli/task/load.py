"""Task files (YAML) -> `Task`; every problem is one ConfigError line "file: key.path: problem"."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

import numpy as np
from ..chain import parse_angle
from ..dof import TaskDoF
from ..errors import ConfigError, did_you_mean
from ..yamlsafe import load_yaml
from .environment import parse_bodies, parse_environment
from .schema import (Accuracy, BaseRegion, Catalogs, Conditioning, CsvSamples, DriveTrain,
                     Hessian, JointLimits, LinkLengths, ObjectiveWeights, Payload, Profile,
                     SolverSettings, Task, Waypoints)

WAYPOINT_SIZE = {TaskDoF.PLANAR: 3, TaskDoF.SCHOENFLIES: 4, TaskDoF.GENERAL: 6}
WAYPOINT_LAYOUT = {TaskDoF.PLANAR: "[x, y, yaw]", TaskDoF.SCHOENFLIES: "[x, y, z, yaw]",
                   TaskDoF.GENERAL: "[x, y, z, roll, pitch, yaw]"}


class _Reader:
    """Typed access to a YAML mapping with the file name and key path in every error."""

    def __init__(self, file: str):
        self.file = file

    def fail(self, key: str, problem: str):
        raise ConfigError(f"{self.file}: {key}: {problem}")

    def mapping(self, value, key: str, allowed: tuple[str, ...]) -> dict:
        if not isinstance(value, dict):
            self.fail(key, f"expected a mapping, got {type(value).__name__}")
        unknown = [k for k in value if k not in allowed]
        if unknown:
            self.fail(f"{key}.{unknown[0]}" if key else str(unknown[0]),
                      f"unknown key{did_you_mean(unknown[0], allowed)}; expected one of "
                      f"{', '.join(allowed)}")
        return value

    def number(self, value, key: str, lo: float = -math.inf, hi: float = math.inf,
               open_lo: bool = False) -> float:
        if isinstance(value, str):
            parsed = parse_angle(value.strip())
            value = parsed if parsed is not None else value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(key, f"expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            self.fail(key, f"{value!r} is not finite")
        if value < lo or value > hi or (open_lo and value == lo):
            bound = f"> {lo:g}" if open_lo else f">= {lo:g}"
            self.fail(key, f"{value:g} out of range (must be {bound}"
                      + (f" and <= {hi:g})" if math.isfinite(hi) else ")"))
        return value

    def integer(self, value, key: str, lo: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, f"expected an integer, got {value!r}")
        if value < lo:
            self.fail(key, f"{value} out of range (must be >= {lo})")
        return value

    def vector(self, value, key: str, size: int, **kw) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)):
            self.fail(key, f"expected a list of {size} numbers, got {value!r}")
        if len(value) != size:
            self.fail(key, f"expected {size} numbers, got {len(value)}")
        return tuple(self.number(v, f"{key}[{i}]", **kw) for i, v in enumerate(value))

    def range(self, value, key: str, **kw) -> tuple[float, float]:
        lo, hi = self.vector(value, key, 2, **kw)
        if lo > hi:
            self.fail(key, f"lower bound {lo:g} above upper bound {hi:g}")
        return lo, hi

    def boolean(self, value, key: str) -> bool:
        if not isinstance(value, bool):
            self.fail(key, f"expected true or false, got {value!r}")
        return value

    def enum(self, value, key: str, kind):
        try:
            return kind(str(value).strip().lower())
        except ValueError:
            self.fail(key, f"unknown value {value!r}; expected one of "
                      f"{', '.join(m.value for m in kind)}")

    def existing_file(self, value, key: str, folder: Path) -> Path:
        if not isinstance(value, str) or not value:
            self.fail(key, f"expected a file path, got {value!r}")
        path = (folder / value).resolve()
        if not path.is_file():
            self.fail(key, f"file not found: {path}")
        return path

    def section(self, raw: dict, key: str, cls, fields: dict[str, Callable[[Any, str], Any]]):
        value = self.mapping(raw.get(key, {}), key, tuple(fields))
        return cls(**{k: conv(v, f"{key}.{k}") for k, v in value.items()
                      for conv in [fields[k]]})


def load_task(path: str | Path) -> Task:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: file not found")
    return parse_task(load_yaml(path, ConfigError), path)


_TOP = ("name", "dof", "trajectory", "n_samples", "gravity_m_s2", "payload", "tool_offset_m",
        "base", "link_lengths", "joint_limits", "conditioning", "objective", "solver", "seed",
        "catalogs", "drivetrain", "environment", "bodies", "accuracy")


def parse_task(raw, path: Path) -> Task:
    r = _Reader(str(path))
    folder = path.parent
    raw = r.mapping(raw if raw is not None else {}, "", _TOP)
    for key in ("name", "dof", "trajectory"):
        if key not in raw:
            r.fail(key, "missing")
    if not isinstance(raw["name"], str) or not raw["name"].strip():
        r.fail("name", f"expected a non-empty string, got {raw['name']!r}")
    try:
        dof = TaskDoF.parse(raw["dof"])
    except ConfigError:
        r.fail("dof", f"unknown DoF {raw['dof']!r}; expected one of "
               f"{', '.join(m.value for m in TaskDoF)}")
    trajectory = _trajectory(r, raw["trajectory"], dof, folder)
    num = r.number
    pos = lambda v, k: r.number(v, k, 0.0, open_lo=True)  # noqa: E731
    nonneg = lambda v, k: r.number(v, k, 0.0)  # noqa: E731
    kw: dict[str, Any] = {}
    if "n_samples" in raw:
        kw["n_samples"] = r.integer(raw["n_samples"], "n_samples", 2)
        if isinstance(trajectory, CsvSamples):
            r.fail("n_samples", "not allowed with trajectory.csv (the file's rows are the samples)")
    if "gravity_m_s2" in raw:
        kw["gravity_m_s2"] = r.vector(raw["gravity_m_s2"], "gravity_m_s2", 3)
    if "tool_offset_m" in raw:
        kw["tool_offset_m"] = r.vector(raw["tool_offset_m"], "tool_offset_m", 3)
    if "seed" in raw:
        kw["seed"] = r.integer(raw["seed"], "seed", 0)
    kw["payload"] = r.section(raw, "payload", Payload, {
        "mass_kg": nonneg, "com_m": lambda v, k: r.vector(v, k, 3),
        "inertia_kgm2": lambda v, k: _inertia(r, v, k)})
    kw["base"] = r.section(raw, "base", BaseRegion, {
        "x_m": r.range, "y_m": r.range, "z_m": r.range, "yaw_free": r.boolean, "yaw_rad": num})
    kw["link_lengths"] = r.section(raw, "link_lengths", LinkLengths, {"a_m": r.range,
                                                                      "d_m": r.range})
    kw["joint_limits"] = r.section(raw, "joint_limits", JointLimits, {
        "revolute_rad": r.range, "prismatic_m": r.range})
    kw["conditioning"] = r.section(raw, "conditioning", Conditioning, {
        "max_condition": lambda v, k: r.number(v, k, 1.0, open_lo=True),
        "characteristic_length_m": pos})
    kw["objective"] = r.section(raw, "objective", ObjectiveWeights, {
        "effort": nonneg, "size": nonneg, "joint_velocity": nonneg, "condition": nonneg,
        "effort_reference_nm": pos})
    kw["solver"] = r.section(raw, "solver", SolverSettings, {
        "starts": lambda v, k: r.integer(v, k, 1), "candidates": lambda v, k: r.integer(v, k, 1),
        "keypoints": lambda v, k: r.integer(v, k, 2), "max_iter": lambda v, k: r.integer(v, k, 1),
        "tol": pos, "constr_viol_tol": pos, "hessian": lambda v, k: r.enum(v, k, Hessian),
        "fallback_starts": lambda v, k: r.integer(v, k, 0),
        "stop_after_failures": lambda v, k: r.integer(v, k, 0),
        "stop_after_infeasible": lambda v, k: r.integer(v, k, 0)})
    kw["catalogs"] = r.section(raw, "catalogs", Catalogs, {
        k: (lambda v, key: r.existing_file(v, key, folder))
        for k in ("motors", "gears", "linear_drives", "tubes")})
    kw["drivetrain"] = r.section(raw, "drivetrain", DriveTrain, {
        "objective": lambda v, k: _objective(r, v, k), "material": lambda v, k: _text(r, v, k),
        "safety_factor": pos, "stress": r.boolean,
        "population": lambda v, k: r.integer(v, k, 4),
        "generations": lambda v, k: r.integer(v, k, 1),
        "stall_generations": lambda v, k: r.integer(v, k, 1), "warm_start": r.boolean})
    if "environment" in raw:
        kw["environment"] = parse_environment(r, raw["environment"])
    kw["bodies"] = parse_bodies(r, raw.get("bodies", {}))
    if "accuracy" in raw:
        kw["accuracy"] = r.section(raw, "accuracy", Accuracy, {
            k: pos for k in ("max_deviation_m", "max_payload_deviation_m",
                             "min_natural_frequency_hz", "encoder_revolute_rad",
                             "encoder_prismatic_m")})
    return Task(name=raw["name"].strip(), dof=dof, trajectory=trajectory, source=path.resolve(),
                **kw)


def _text(r: _Reader, value, key: str) -> str:
    if not isinstance(value, str) or not value.strip():
        r.fail(key, f"expected a non-empty string, got {value!r}")
    return value.strip()


def _objective(r: _Reader, value, key: str) -> str:
    allowed = ("mass", "energy", "deflection")
    parts = [p.strip() for p in _text(r, value, key).split(",")]
    bad = [p for p in parts if p not in allowed]
    if bad or len(set(parts)) != len(parts) or len(parts) > 2:
        r.fail(key, f"{value!r}: expected mass, energy, deflection or a pair of them "
               f"(mass,energy, mass,deflection, ...)")
    return ",".join(parts)


def _inertia(r: _Reader, value, key: str):
    if isinstance(value, (list, tuple)) and len(value) == 6 and not isinstance(value[0], list):
        xx, xy, xz, yy, yz, zz = r.vector(value, key, 6)
        rows = ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz))
    elif isinstance(value, (list, tuple)) and len(value) == 3:
        rows = tuple(r.vector(row, f"{key}[{i}]", 3) for i, row in enumerate(value))
        if any(abs(rows[i][j] - rows[j][i]) > 1e-12 for i in range(3) for j in range(3)):
            r.fail(key, "inertia matrix is not symmetric")
    else:
        r.fail(key, "expected [xx, xy, xz, yy, yz, zz] or a 3x3 matrix")
    if np.linalg.eigvalsh(np.array(rows)).min() < -1e-12:
        r.fail(key, "inertia matrix is not positive semi-definite")
    return rows


def _trajectory(r: _Reader, value, dof: TaskDoF, folder: Path):
    allowed = ("waypoints", "csv", "profile", "max_velocity_m_s", "max_acceleration_m_s2",
               "max_angular_velocity_rad_s", "max_angular_acceleration_rad_s2", "durations_s")
    value = r.mapping(value, "trajectory", allowed)
    if ("waypoints" in value) == ("csv" in value):
        r.fail("trajectory", "give exactly one of waypoints and csv")
    if "csv" in value:
        extra = [k for k in value if k != "csv"]
        if extra:
            r.fail(f"trajectory.{extra[0]}", "not allowed with trajectory.csv")
        return CsvSamples(r.existing_file(value["csv"], "trajectory.csv", folder))
    wps = value["waypoints"]
    if not isinstance(wps, list) or len(wps) < 2:
        r.fail("trajectory.waypoints", "expected a list of at least 2 poses")
    size = WAYPOINT_SIZE[dof]
    poses = []
    for i, wp in enumerate(wps):
        key = f"trajectory.waypoints[{i}]"
        if not isinstance(wp, list) or len(wp) != size:
            got = f"{len(wp)} numbers" if isinstance(wp, list) else repr(wp)
            r.fail(key, f"a {dof.value} waypoint is {WAYPOINT_LAYOUT[dof]} ({size} numbers), "
                   f"got {got}")
        poses.append(r.vector(wp, key, size))
    kw: dict[str, Any] = {}
    if "profile" in value:
        kw["profile"] = r.enum(value["profile"], "trajectory.profile", Profile)
    for k in allowed[3:7]:  # the four limits
        if k in value:
            kw[k] = r.number(value[k], f"trajectory.{k}", 0.0, open_lo=True)
    if "durations_s" in value:
        d = value["durations_s"]
        if not isinstance(d, list) or len(d) != len(poses) - 1:
            r.fail("trajectory.durations_s", f"expected {len(poses) - 1} durations (one per "
                   f"segment), got {d!r}")
        kw["durations_s"] = tuple(r.number(x, f"trajectory.durations_s[{i}]", 0.0, open_lo=True)
                                  for i, x in enumerate(d))
    return Waypoints(poses=tuple(poses), **kw)
