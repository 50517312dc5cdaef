"""The three reference robots of the paper's Table 1, with plausible inertial parameters.

MDH tables from ../shared/reference/reference-robots.md (Craig / Khalil-Kleinfinger with
beta = b = 0). The design lengths are free parameters (rho) with the table values as nominal.
Inertial parameters: masses and centres of mass of the real robots' order of magnitude,
inertia of solid cylinders about the centre of mass; they are examples, not datasheet values.
"""

from __future__ import annotations

import math

import numpy as np

from .chain import Chain, Joint, JointType
from .errors import ConfigError
from .symbolic.inertia import barycentric_to_delta

PI2 = math.pi / 2


def _scara() -> Chain:
    return Chain("scara", (
        Joint(JointType.R, theta="q", d=0.40),
        Joint(JointType.R, a="a2", theta="q"),
        Joint(JointType.P, a="a3", d="q", offset=0.10),
        Joint(JointType.R, theta="q", d=0.05),
    ), nominal={"a2": 0.35, "a3": 0.25})


def _industrial() -> Chain:
    return Chain("industrial", (
        Joint(JointType.R, d="d1", theta="q"),
        Joint(JointType.R, alpha=-PI2, a="a2", theta="q", offset=-PI2),
        Joint(JointType.R, a="a3", theta="q"),
        Joint(JointType.R, alpha=-PI2, a="a4", theta="q", d="d4"),
        Joint(JointType.R, alpha=PI2, theta="q"),
        Joint(JointType.R, alpha=-PI2, theta="q", d="d6"),
    ), nominal={"d1": 0.400, "a2": 0.025, "a3": 0.455, "a4": 0.035, "d4": 0.420, "d6": 0.080})


def _lwr() -> Chain:
    return Chain("lwr", (
        Joint(JointType.R, d="d1", theta="q"),
        Joint(JointType.R, alpha=PI2, theta="q"),
        Joint(JointType.R, alpha=-PI2, theta="q", d="d3"),
        Joint(JointType.R, alpha=-PI2, theta="q"),
        Joint(JointType.R, alpha=PI2, theta="q", d="d5"),
        Joint(JointType.R, alpha=PI2, theta="q"),
        Joint(JointType.R, alpha=-PI2, theta="q", d=0.078),
    ), nominal={"d1": 0.31, "d3": 0.40, "d5": 0.39})


_LINKS = {  # mass kg, centre of mass in the link frame m, cylinder radius m, length m
    "scara": [(6.0, (0.00, 0.00, -0.10), 0.08, 0.20), (4.0, (0.18, 0.01, 0.02), 0.05, 0.35),
              (2.0, (0.02, -0.01, -0.08), 0.03, 0.25), (0.8, (0.00, 0.005, -0.02), 0.03, 0.05)],
    "industrial": [(20.0, (0.02, 0.01, -0.08), 0.12, 0.40), (12.0, (0.22, 0.01, 0.05), 0.08, 0.455),
                   (8.0, (0.03, -0.05, 0.02), 0.07, 0.20), (3.0, (0.00, 0.02, -0.12), 0.05, 0.42),
                   (1.5, (0.00, -0.01, 0.01), 0.04, 0.10), (0.5, (0.00, 0.003, -0.02), 0.03, 0.05)],
    "lwr": [(2.7, (0.00, -0.03, -0.12), 0.06, 0.31), (2.7, (0.00, 0.05, 0.03), 0.06, 0.20),
            (2.5, (0.00, 0.03, -0.13), 0.06, 0.40), (2.5, (0.00, -0.05, 0.03), 0.06, 0.20),
            (1.7, (0.00, -0.02, -0.12), 0.05, 0.39), (1.6, (0.00, 0.01, 0.02), 0.05, 0.10),
            (0.3, (0.00, 0.001, -0.01), 0.04, 0.03)],
}

REFERENCE_ROBOTS = {"scara": _scara, "industrial": _industrial, "lwr": _lwr}


def reference_chain(name: str) -> Chain:
    try:
        return REFERENCE_ROBOTS[name]()
    except KeyError:
        raise ConfigError(f"unknown robot {name!r}; choose from "
                          f"{', '.join(REFERENCE_ROBOTS)}") from None


def reference_delta(name: str) -> np.ndarray:
    """Inertial parameters delta (10 n) of a reference robot, about the link frame origins."""
    if name not in _LINKS:
        raise ConfigError(f"unknown robot {name!r}")
    parts = []
    for mass, com, radius, length in _LINKS[name]:
        ixx = mass * (3 * radius**2 + length**2) / 12
        izz = mass * radius**2 / 2
        parts.append(barycentric_to_delta(mass, com, np.diag([ixx, ixx * 0.9, izz])))
    return np.concatenate(parts)
