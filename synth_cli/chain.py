"""Serial chains as data: joints in the modified DH convention of Khalil and Kleinfinger.

The transform from frame i-1 to frame i is

    RotZ(beta_i) TransZ(b_i) RotX(alpha_i) TransX(a_i) RotZ(theta_i) TransZ(d_i)

(beta = b = 0 gives Craig's modified DH). An R joint adds ``q_i + offset_i`` to theta_i, a P
joint adds ``q_i + offset_i`` to d_i. Every entry is a number or the name of a free kinematic
parameter (an element of rho). The entry that carries the joint variable may also be written as
the marker ``q`` or ``q<i>``; it then contributes nothing beyond ``q_i + offset_i``.

The base placement (frame 0 in the world frame) and the end-effector frame (relative to frame n)
are `Placement` records whose entries follow the same rule. Lengths in metres, angles in radians.
"""

from __future__ import annotations

import enum
import math
import re
from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping, Union

import numpy as np

from .errors import ConfigError

Entry = Union[float, str]

_QMARK = re.compile(r"^q\d*$")
_PARAM = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
MDH_KEYS = ("beta", "b", "alpha", "a", "theta", "d", "offset")
PLACEMENT_KEYS = ("x", "y", "z", "roll", "pitch", "yaw")


class JointType(enum.Enum):
    R = "R"
    P = "P"


def is_joint_marker(entry: Entry) -> bool:
    return isinstance(entry, str) and bool(_QMARK.match(entry))


def _entry(value, where: str) -> Entry:
    """Validate one table entry: a finite number, a parameter name or a simple pi expression."""
    if isinstance(value, bool):
        raise ConfigError(f"{where}: expected a number or a parameter name, got {value!r}")
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise ConfigError(f"{where}: {value!r} is not a finite number")
        return float(value)
    if isinstance(value, str):
        text = value.strip()
        number = parse_angle(text)
        if number is not None:
            return number
        if _PARAM.match(text):
            return text
    raise ConfigError(f"{where}: expected a number or a parameter name, got {value!r}")


_PI_EXPR = re.compile(r"^(-?)(\d*\.?\d*)?\*?pi(?:/(\d+(?:\.\d*)?))?$")


def parse_angle(text: str) -> float | None:
    """'pi', '-pi/2', '2*pi/3', '0.5' -> float; anything else -> None."""
    try:
        return float(text)
    except ValueError:
        pass
    m = _PI_EXPR.match(text.replace(" ", ""))
    if not m:
        return None
    sign = -1.0 if m.group(1) else 1.0
    factor = float(m.group(2)) if m.group(2) not in (None, "") else 1.0
    divisor = float(m.group(3)) if m.group(3) else 1.0
    return sign * factor * math.pi / divisor


def value_of(entry: Entry, rho: Mapping[str, float]) -> float:
    """The numeric value of an entry; a joint-variable marker counts as 0."""
    if isinstance(entry, str):
        return 0.0 if is_joint_marker(entry) else float(rho[entry])
    return float(entry)


def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """RotZ(yaw) RotY(pitch) RotX(roll): the orientation convention of placements and poses."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def rpy_of(r) -> tuple[float, float, float]:
    """(roll, pitch, yaw) with r = RotZ(yaw) RotY(pitch) RotX(roll): the inverse of `rot_rpy`
    (also URDF's convention)."""
    r = np.asarray(r, dtype=float)
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    if abs(math.cos(pitch)) < 1e-12:  # gimbal lock: everything into yaw
        return 0.0, pitch, math.atan2(-r[0, 1], r[1, 1])
    return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])


def _h(rot=None, p=(0.0, 0.0, 0.0)) -> np.ndarray:
    m = np.eye(4)
    if rot is not None:
        m[:3, :3] = rot
    m[:3, 3] = p
    return m


@dataclass(frozen=True)
class Joint:
    """One joint and the link after it, in Khalil-Kleinfinger MDH."""

    type: JointType
    beta: Entry = 0.0
    b: Entry = 0.0
    alpha: Entry = 0.0
    a: Entry = 0.0
    theta: Entry = 0.0
    d: Entry = 0.0
    offset: Entry = 0.0

    def __post_init__(self):
        if not isinstance(self.type, JointType):
            object.__setattr__(self, "type", JointType(self.type))
        for key in MDH_KEYS:
            value = getattr(self, key)
            if is_joint_marker(value):
                if key != self.variable_key:
                    raise ConfigError(f"joint entry {key}: the joint variable {value!r} belongs "
                                      f"in {self.variable_key} of a {self.type.value} joint")
                continue
            object.__setattr__(self, key, _entry(value, f"joint entry {key}"))

    @property
    def variable_key(self) -> str:
        return "theta" if self.type is JointType.R else "d"

    def entries(self) -> dict[str, Entry]:
        return {key: getattr(self, key) for key in MDH_KEYS}

    def constant_transform(self, rho: Mapping[str, float]) -> np.ndarray:
        """4 x 4 transform of frame i in frame i-1 at q_i = 0 (offset included), numeric."""
        e = {k: value_of(v, rho) for k, v in self.entries().items()}
        e["theta" if self.type is JointType.R else "d"] += e["offset"]
        return (_h(rot_z(e["beta"])) @ _h(p=(0, 0, e["b"])) @ _h(rot_x(e["alpha"]))
                @ _h(p=(e["a"], 0, 0)) @ _h(rot_z(e["theta"])) @ _h(p=(0, 0, e["d"])))


@dataclass(frozen=True)
class Placement:
    """A rigid transform Trans(x, y, z) RotZ(yaw) RotY(pitch) RotX(roll); entries may be free."""

    x: Entry = 0.0
    y: Entry = 0.0
    z: Entry = 0.0
    roll: Entry = 0.0
    pitch: Entry = 0.0
    yaw: Entry = 0.0

    def __post_init__(self):
        for key in PLACEMENT_KEYS:
            object.__setattr__(self, key, _entry(getattr(self, key), f"placement entry {key}"))

    def entries(self) -> dict[str, Entry]:
        return {key: getattr(self, key) for key in PLACEMENT_KEYS}

    def matrix(self, rho: Mapping[str, float] | None = None) -> np.ndarray:
        """4 x 4 homogeneous transform, numeric (free entries from `rho`)."""
        e = {k: value_of(v, rho or {}) for k, v in self.entries().items()}
        return _h(rot_rpy(e["roll"], e["pitch"], e["yaw"]), (e["x"], e["y"], e["z"]))


@dataclass(frozen=True)
class Chain:
    """A serial chain: joints, base placement, end-effector frame and nominal values of rho."""

    name: str
    joints: tuple[Joint, ...]
    base: Placement = field(default_factory=Placement)
    ee: Placement = field(default_factory=Placement)
    nominal: tuple[tuple[str, float], ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "joints", tuple(self.joints))
        if not self.joints:
            raise ConfigError(f"chain {self.name}: a chain needs at least one joint")
        if isinstance(self.nominal, Mapping):
            object.__setattr__(self, "nominal", tuple(self.nominal.items()))
        unknown = set(dict(self.nominal)) - set(self.params)
        if unknown:
            raise ConfigError(f"chain {self.name}: nominal values for unknown parameters "
                              f"{sorted(unknown)}")

    @property
    def n(self) -> int:
        return len(self.joints)

    @property
    def types(self) -> str:
        return "".join(j.type.value for j in self.joints)

    @cached_property
    def params(self) -> tuple[str, ...]:
        """Names of rho in order of first appearance: joints, then base, then end effector
        (computed once: the chain is frozen)."""
        names: list[str] = []
        for record in (*self.joints, self.base, self.ee):
            for value in record.entries().values():
                if isinstance(value, str) and not is_joint_marker(value) and value not in names:
                    names.append(value)
        return tuple(names)

    @cached_property
    def n_rho(self) -> int:
        return len(self.params)

    def rho_vector(self, values: Mapping[str, float] | None = None) -> list[float]:
        """rho as a list in `params` order; missing entries come from `nominal`."""
        merged = dict(self.nominal)
        merged.update(values or {})
        missing = [p for p in self.params if p not in merged]
        if missing:
            raise ConfigError(f"chain {self.name}: no value for parameters {missing}")
        return [float(merged[p]) for p in self.params]
