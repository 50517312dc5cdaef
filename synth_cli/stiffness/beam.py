"""A round link tube as an Euler-Bernoulli cantilever: tip twist from the loads it carries.

Beam frame: x along the tube from the clamped root to the tip. Twist (d; theta) at the tip,
wrench (F; M). Loads are given as wrenches about the ROOT (that is what the joint-wrench
regressor delivers): a tip load with root wrench (F, M_0) has the tip moment M_0 - L x F.
Its own distributed load (weight and inertia of a rigid slender tube: force density linear in
the distance s from the root) is fixed by its resultant: force F and first moment G, M_0 = x
cross G; the axial force and the torque are taken as uniform along the tube.

Each compliance is 1/(EA) B_ax + 1/(EI) B_bend + 1/(GJ) B_tor with fixed matrices of L.
"""

from __future__ import annotations

import numpy as np


def tip_bases(length: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(B_ax, B_bend, B_tor), 6 x 6: tip twist = sum B_k / stiffness_k @ tip wrench."""
    L = float(length)
    ax, bend, tor = np.zeros((6, 6)), np.zeros((6, 6)), np.zeros((6, 6))
    ax[0, 0] = L
    tor[3, 3] = L
    bend[1, 1] = bend[2, 2] = L**3 / 3
    bend[4, 4] = bend[5, 5] = L
    bend[1, 5] = bend[5, 1] = L**2 / 2
    bend[2, 4] = bend[4, 2] = -L**2 / 2
    return ax, bend, tor


def tip_compliance(length, ea, ei, gj) -> np.ndarray:
    """6 x 6 tip compliance of a cantilever (twist = C wrench, both at the tip)."""
    ax, bend, tor = tip_bases(length)
    return ax / ea + bend / ei + tor / gj


def root_shift(length: float) -> np.ndarray:
    """6 x 6: root wrench (F, M about the root) -> the same wrench about the tip."""
    s = np.eye(6)
    L = float(length)
    # M_tip = M_0 - (L e_x) x F: (L e_x) x F = (0, -L F_z, L F_y)
    s[4, 2] = L
    s[5, 1] = -L
    return s


def distributed_bases(length: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(D_ax, D_bend, D_tor), 6 x 6: tip twist from a load distributed along the tube, given
    by its root wrench (F, M_0). Transverse: density p(s) = a + b s with resultant F and first
    moment G (M_0 = e_x x G, so G_y = M_z, G_z = -M_y):
    deflection (-F L^3 / 20 + 7 G L^2 / 20) / EI, slope (-F L^2 / 12 + G L / 2) / EI
    (a uniform load, G = F L / 2, gives F L^3 / 8 and F L^2 / 6). Axial and torque: uniform,
    F L / (2 EA) and M_x L / (2 GJ)."""
    L = float(length)
    ax, bend, tor = np.zeros((6, 6)), np.zeros((6, 6)), np.zeros((6, 6))
    ax[0, 0] = L / 2
    tor[3, 3] = L / 2
    # y: deflection d_y and slope theta_z from F_y and G_y = M_z
    bend[1, 1], bend[1, 5] = -L**3 / 20, 7 * L**2 / 20
    bend[5, 1], bend[5, 5] = -L**2 / 12, L / 2
    # z: deflection d_z from F_z and G_z = -M_y; slope theta_y = -(dz/ds)
    bend[2, 2], bend[2, 4] = -L**3 / 20, -7 * L**2 / 20
    bend[4, 2], bend[4, 4] = L**2 / 12, L / 2
    return ax, bend, tor
