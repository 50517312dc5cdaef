"""The design encoding of loop 3 and the inertial parameters of a design.

Genes, in this order: per joint a motor index and a transmission index (a gear for a revolute
joint, a linear drive for a prismatic one); per link with a tube (length > 1 mm) an outer-
diameter index and a wall-thickness index. Catalog entries are sorted by size, so neighbouring
indices are similar parts.

delta is affine in a few design quantities c. The drive of joint j >= 2 sits on link j-1 (the
drive of joint 1 on the base): its motor and its transmission are each a solid cylinder of the
catalog mass and housing size (`catalog.housing`), coaxial with the joint axis z_j and centred
at O_j; per drive this gives three quantities, the mass m_j and, with u = z_j, the inertia about
O_j s_perp (I - u u^T) + s_ax u u^T, where s_perp = sum m (3 r^2 + L^2) / 12 and
s_ax = sum m r^2 / 2 over its two parts. Per tube: its mass m and s = m (R^2 + r^2).
delta = delta_0 + A c, where delta_0 is the payload (on the last link) plus any fixed extra
delta. Rotor and gear-input inertia act at joint j as ratio^2 (J_motor + J_input) qdd_j and are
kept apart from delta.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..catalog import Catalogs
from ..chain import JointType
from ..errors import ConfigError
from ..catalog.housing import housing_of
from .geometry import (LinkGeometry, housing_columns, point_mass_column, tube_columns,
                       tube_frame)
from .settings import Payload

MIN_TUBE_M = 1e-3


@dataclass(frozen=True, eq=False)
class DesignSpace:
    """Gene layout, per-gene upper bounds, component tables and the affine delta model."""

    n: int
    types: tuple[JointType, ...]
    catalogs: Catalogs
    tube_links: tuple[int, ...]          # 0-based links that carry a tube
    upper: np.ndarray                    # number of choices per gene
    A: np.ndarray                        # 10 n x n_c
    delta0: np.ndarray                   # 10 n
    tube_rot: tuple[np.ndarray, ...]     # per tube: rows (axis, e1, e2) in the link frame
    geometry: LinkGeometry
    density_kg_m3: float
    yield_pa: float
    payload_delta: np.ndarray | None = None   # the payload's share of delta0 (10 n)

    @property
    def n_genes(self) -> int:
        return self.upper.size

    @property
    def n_c(self) -> int:
        return self.A.shape[1]

    def tube_quantity_columns(self, m: int) -> tuple[int, int]:
        """The columns of c (`quantities`) of tube m (the m-th of `tube_links`): its mass and
        m (R^2 + r^2)."""
        if not 0 <= m < len(self.tube_links):
            raise IndexError(f"tube {m} out of range ({len(self.tube_links)} tubes)")
        first = 3 * (self.n - 1) + 2 * m
        return first, first + 1

    def gene_names(self) -> list[str]:
        names = []
        for j in range(self.n):
            names += [f"motor{j + 1}", ("gear" if self.types[j] is JointType.R
                                        else "linear_drive") + str(j + 1)]
        for i in self.tube_links:
            names += [f"tube_od{i + 1}", f"tube_wall{i + 1}"]
        return names

    @cached_property
    def _tables(self):
        """Per-part arrays of the motor, gear and linear-drive catalogs (built once)."""
        cat = self.catalogs
        return _motor_table(cat), _gear_table(cat), _linear_table(cat)

    @cached_property
    def _joint_tables(self):
        """The catalog columns `drive_properties` and `housings` read, as two tables indexed
        by part for all joints at once: motors (7 + 2 rows: j, mass, s_perp, s_ax, t_peak,
        t_rated, w, diameter, length), and the gears followed by the linear drives (9 + 2
        rows: ratio, eta, j_in, mass, s_perp, s_ax, in_w, peak, rated, diameter, length),
        with each joint's offset into the second (0 for a revolute joint, the number of
        gears for a prismatic one). The values are the `_tables` ones."""
        m, g, lin = self._tables
        mkeys = ("j", "mass", "s_perp", "s_ax", "t_peak", "t_rated", "w", "diameter", "length")
        tkeys = ("ratio", "eta", "j_in", "mass", "s_perp", "s_ax", "in_w", "peak", "rated",
                 "diameter", "length")
        motors = np.stack([np.asarray(m[k], dtype=float) for k in mkeys])
        trans = np.concatenate([np.stack([np.asarray(tab[k], dtype=float) for k in tkeys])
                                for tab in (g, lin)], axis=1)
        n_gears = np.asarray(g["ratio"]).size
        offset = np.array([0 if t is JointType.R else n_gears for t in self.types],
                          dtype=np.int64)
        return motors, trans, offset[:, None]

    # -- component properties for a population X (P x n_genes) -----------------------------
    def drive_tables(self, X) -> tuple[np.ndarray, np.ndarray]:
        """The motor rows (7 x n x P: j, mass, s_perp, s_ax, t_peak, t_rated, w) and the
        transmission rows (9 x n x P: ratio, eta, j_in, mass, s_perp, s_ax, in_w, peak, rated)
        of each joint's parts, C-contiguous: one gather per table (`_joint_tables`)."""
        X = np.asarray(X)
        motors, trans, offset = self._joint_tables
        mt = motors[:7, X[:, 0:2 * self.n:2].T]            # 7 x n x P
        tt = trans[:9, X[:, 1:2 * self.n:2].T + offset]     # 9 x n x P
        return np.ascontiguousarray(mt), np.ascontiguousarray(tt)

    def drive_properties(self, X, tables=None) -> dict[str, np.ndarray]:
        """Per joint and design (n x P): ratio, efficiency, reflected inertia, masses, limits.

        One gather per table for all joints (`drive_tables`, or `tables` already gathered);
        the sums and products are the per-joint ones (`tests/test_selection_overheads.py`
        keeps the loop over the joints)."""
        mt, tt = self.drive_tables(X) if tables is None else tables
        out = {"ratio": tt[0], "eta": tt[1], "j_in": mt[0] + tt[2], "mass": mt[1] + tt[3],
               "t_peak": mt[4], "t_rated": mt[5], "w_max": mt[6], "in_w_max": tt[6],
               "out_peak": tt[7], "out_rated": tt[8],
               "s_perp": mt[2] + tt[4], "s_ax": mt[3] + tt[5], "motor_mass": mt[1],
               "transmission_mass": tt[3]}
        out["j_reflected"] = out["ratio"] ** 2 * out["j_in"]
        return out

    def housings(self, X) -> tuple[np.ndarray, np.ndarray]:
        """(radius, length) per joint and design (n x P) of each drive's housing envelope: the
        motor's and the transmission's housing cylinders (`catalog.housing`), both centred at
        O_j along z_j, lie in the cylinder of radius max(D_motor, D_trans) / 2 and length
        max(L_motor, L_trans) (the drive body of `bodies:`, `pipeline.bodies.selected_sizes`)."""
        X = np.asarray(X)
        motors, trans, offset = self._joint_tables
        mt = motors[7:, X[:, 0:2 * self.n:2].T]             # diameter, length: 2 x n x P
        tt = trans[9:, X[:, 1:2 * self.n:2].T + offset]
        return np.maximum(mt[0], tt[0]) / 2, np.maximum(mt[1], tt[1])

    def housing_lengths(self, j: int) -> np.ndarray:
        """The distinct envelope lengths (`housings`) joint j (0-based) can have, sorted."""
        m, g, lin = self._tables
        tab = g if self.types[j] is JointType.R else lin
        return np.unique(np.maximum(m["length"][:, None], tab["length"][None, :]))

    @cached_property
    def _tube_tables(self):
        """(outer diameters, wall thicknesses, tube lengths per tube) as arrays, built once."""
        return (np.asarray(self.catalogs.tubes.outer_diameters_m),
                np.asarray(self.catalogs.tubes.wall_thicknesses_m),
                np.array([self.geometry.tube_length(i) for i in self.tube_links]))

    def tube_properties(self, X) -> dict[str, np.ndarray]:
        """Per tube and design (n_tubes x P): radii, mass, area, section moduli."""
        X = np.asarray(X)
        off = 2 * self.n
        ods, walls, lengths = self._tube_tables
        big_r = ods[X[:, off::2].T] / 2 if self.tube_links else np.zeros((0, X.shape[0]))
        wall = walls[X[:, off + 1::2].T] if self.tube_links else np.zeros((0, X.shape[0]))
        small_r = big_r - wall
        area = np.pi * (big_r**2 - small_r**2)
        mass = self.density_kg_m3 * area * lengths[:, None] if self.tube_links else area
        w_bend = np.pi * (big_r**4 - small_r**4) / (4 * np.where(big_r > 0, big_r, 1))
        return {"R": big_r, "r": small_r, "area": area, "mass": mass, "w_bend": w_bend,
                "w_torsion": 2 * w_bend}

    def quantities(self, X, drives=None, tubes=None) -> np.ndarray:
        """c (n_c x P): per drive of joints 2..n (m, s_perp, s_ax), then per tube
        (m, m (R^2 + r^2)); `tube_quantity_columns` names a tube's pair."""
        drives = drives or self.drive_properties(X)
        tubes = tubes or self.tube_properties(X)
        s = tubes["mass"] * (tubes["R"] ** 2 + tubes["r"] ** 2)
        p = drives["mass"].shape[1]
        parts = [np.stack([drives["mass"][1:], drives["s_perp"][1:], drives["s_ax"][1:]],
                          axis=1).reshape(-1, p)]
        if self.tube_links:
            parts.append(np.stack([tubes["mass"], s], axis=1).reshape(-1, tubes["mass"].shape[1]))
        return np.concatenate(parts, axis=0)

    def quantities_and_one(self, X, drives, tubes) -> np.ndarray:
        """`quantities` with a row of ones below (n_c + 1 x P), written in place: the same
        values as stacking them."""
        p = drives["mass"].shape[1]
        k = 3 * (self.n - 1)
        c = np.empty((self.n_c + 1, p))
        c[0:k:3], c[1:k:3], c[2:k:3] = (drives["mass"][1:], drives["s_perp"][1:],
                                        drives["s_ax"][1:])
        if self.tube_links:
            c[k:self.n_c:2] = tubes["mass"]
            c[k + 1:self.n_c:2] = tubes["mass"] * (tubes["R"] ** 2 + tubes["r"] ** 2)
        c[self.n_c] = 1.0
        return c

    def delta(self, X) -> np.ndarray:
        """delta (10 n x P) of each design (drives, tubes, payload, extra)."""
        return self.delta0[:, None] + self.A @ self.quantities(X)

    def total_mass(self, X, drives=None, tubes=None) -> np.ndarray:
        drives = drives or self.drive_properties(X)
        tubes = tubes or self.tube_properties(X)
        return drives["mass"].sum(axis=0) + tubes["mass"].sum(axis=0)


def _cylinder_moments(parts) -> dict[str, np.ndarray]:
    """Per part: its housing cylinder's diameter and length and s_perp = m (3 r^2 + L^2) / 12,
    s_ax = m r^2 / 2."""
    size = np.array([housing_of(p) for p in parts]).reshape(-1, 2)
    mass = np.array([p.mass_kg for p in parts])
    r2, l2 = (size[:, 0] / 2) ** 2, size[:, 1] ** 2
    return {"s_perp": mass * (3 * r2 + l2) / 12, "s_ax": mass * r2 / 2,
            "diameter": size[:, 0], "length": size[:, 1]}


def _motor_table(cat: Catalogs) -> dict[str, np.ndarray]:
    ms = cat.motors
    return {**_cylinder_moments(ms), "j": np.array([m.rotor_inertia_kgm2 for m in ms]),
            "mass": np.array([m.mass_kg for m in ms]),
            "t_peak": np.array([m.peak_torque_nm for m in ms]),
            "t_rated": np.array([m.rated_torque_nm for m in ms]),
            "w": np.array([m.max_speed_rad_s for m in ms])}


def _gear_table(cat: Catalogs) -> dict[str, np.ndarray]:
    gs = cat.gears
    return {**_cylinder_moments(gs), "ratio": np.array([g.ratio for g in gs]), "eta": np.array([g.efficiency for g in gs]),
            "j_in": np.array([g.input_inertia_kgm2 for g in gs]),
            "mass": np.array([g.mass_kg for g in gs]),
            "in_w": np.array([g.max_input_speed_rad_s for g in gs]),
            "peak": np.array([g.repeated_peak_torque_nm for g in gs]),
            "rated": np.array([g.rated_torque_nm for g in gs])}


def _linear_table(cat: Catalogs) -> dict[str, np.ndarray]:
    ds = cat.linear_drives
    return {**_cylinder_moments(ds), "ratio": np.array([d.ratio for d in ds]), "eta": np.array([d.efficiency for d in ds]),
            "j_in": np.array([d.inertia_kgm2 for d in ds]),
            "mass": np.array([d.mass_kg for d in ds]),
            # the linear speed limit, expressed as the screw (input) speed
            "in_w": np.array([d.max_speed_m_s * d.ratio for d in ds]),
            "peak": np.array([d.peak_force_n for d in ds]),
            "rated": np.array([d.rated_force_n for d in ds])}


def design_space(chain, geometry: LinkGeometry, catalogs: Catalogs, payload: Payload,
                 material: str, extra_delta=None) -> DesignSpace:
    n = chain.n
    types = tuple(j.type for j in chain.joints)
    if any(t is JointType.R for t in types) and not catalogs.gears:
        raise ConfigError("catalog: a revolute joint needs at least one gear")
    if any(t is JointType.P for t in types) and not catalogs.linear_drives:
        raise ConfigError("catalog: a prismatic joint needs at least one linear drive")
    try:
        mat = catalogs.tubes.material(material)
    except KeyError:
        raise ConfigError(f"material {material!r} is not in the tube catalog "
                          f"({', '.join(m.name for m in catalogs.tubes.materials)})") from None
    upper = []
    for t in types:
        upper += [len(catalogs.motors),
                  len(catalogs.gears) if t is JointType.R else len(catalogs.linear_drives)]
    tube_links = tuple(i for i in range(n) if geometry.tube_length(i) > MIN_TUBE_M)
    for _ in tube_links:
        upper += [len(catalogs.tubes.outer_diameters_m), len(catalogs.tubes.wall_thicknesses_m)]
    cols = []
    for j in range(1, n):                           # drive of joint j+1 (1-based) on link j
        perp, ax = housing_columns(geometry.joint_axis[j])
        for v in (point_mass_column(geometry.joint_pos[j]), perp, ax):
            col = np.zeros(10 * n)
            col[10 * (j - 1):10 * j] = v
            cols.append(col)
    rots = []
    for i in tube_links:
        a, b = tube_columns(geometry.tube_end[i])
        for v in (a, b):
            col = np.zeros(10 * n)
            col[10 * i:10 * i + 10] = v
            cols.append(col)
        rots.append(tube_frame(geometry.tube_end[i]))
    delta0 = np.zeros(10 * n)
    delta0[10 * (n - 1):] = payload.delta_in_frame(geometry.ee_rot, geometry.ee_pos)
    payload_delta = delta0.copy()
    if extra_delta is not None:
        extra = np.asarray(extra_delta, dtype=float).reshape(-1)
        if extra.size != 10 * n:
            raise ConfigError(f"extra delta needs {10 * n} entries, got {extra.size}")
        delta0 = delta0 + extra
    return DesignSpace(n=n, types=types, catalogs=catalogs, tube_links=tube_links,
                       upper=np.array(upper, dtype=np.int64),
                       A=np.array(cols).T.reshape(10 * n, -1), delta0=delta0,
                       tube_rot=tuple(rots), geometry=geometry,
                       density_kg_m3=mat.density_kg_m3, yield_pa=mat.yield_strength_pa,
                       payload_delta=payload_delta)
