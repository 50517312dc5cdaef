"""Inertial parameters of a link: the 10-vector delta about the link frame origin.

Order per link: XX, XY, XZ, YY, YZ, ZZ (inertia tensor about the frame origin O_i, in frame i),
MX, MY, MZ (first moment m * r_C), M (mass). SI units: kg m^2, kg m, kg.
"""

from __future__ import annotations

import numpy as np

PARAM_NAMES = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M")


def delta_names(n: int) -> list[str]:
    return [f"{p}{i + 1}" for i in range(n) for p in PARAM_NAMES]


def inertia_matrix(six) -> np.ndarray:
    xx, xy, xz, yy, yz, zz = six
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)


def _skew(v) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def barycentric_to_delta(mass_kg: float, com_m, inertia_com_kgm2) -> np.ndarray:
    """(m, r_C, I_C) -> delta_i by Huygens-Steiner: I_O = I_C + m S(r_C)^T S(r_C)."""
    c = np.asarray(com_m, dtype=float).reshape(3)
    ic = np.asarray(inertia_com_kgm2, dtype=float).reshape(3, 3)
    s = _skew(c)
    io = ic + mass_kg * s.T @ s
    return np.array([io[0, 0], io[0, 1], io[0, 2], io[1, 1], io[1, 2], io[2, 2],
                     *(mass_kg * c), mass_kg])


def delta_to_barycentric(delta_i) -> tuple[float, np.ndarray, np.ndarray]:
    """delta_i -> (m, r_C, I_C); the inverse of `barycentric_to_delta` for m > 0."""
    d = np.asarray(delta_i, dtype=float).reshape(10)
    m = d[9]
    if m <= 0:
        raise ValueError("delta_to_barycentric needs a positive mass")
    c = d[6:9] / m
    s = _skew(c)
    ic = inertia_matrix(d[:6]) - m * s.T @ s
    return m, c, ic
