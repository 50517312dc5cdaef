"""Loop 3's use of the accuracy model (`synth_cli.stiffness`): constraints and the deflection
objective for a whole population at once.

Per design the gear curves (T1, T2, K1, K2, K3; a linear drive is (0, 0, k, k, k)), the tube
section scalars 1 / (E A), 1 / (E I) and the design quantities c go into one batched
`ToolDeflection.evaluate`; the natural-frequency estimate needs the diagonal of the joint-space
inertia, M_jj(t) = R(t) c (one more product, only when its limit is set).
"""

from __future__ import annotations

import numpy as np

from ..chain import JointType
from ..errors import ConfigError
from ..stiffness import ToolDeflection, TubeLoad
from ..stiffness.kinematics import inertia_regressor
from .settings import Accuracy


def curve_tables(catalogs, types):
    """Per transmission catalog (gears, linear drives): (5, n_entries) curve parameters."""
    def gear_row(g):
        if g.torsion_curve is None:
            raise ConfigError(f"catalog: gear {g.name!r} has no torsional stiffness (needed by "
                              f"the accuracy model: torsion_t1..k3 or torsional_rigidity)")
        return g.torsion_curve

    def drive_row(d):
        if d.axial_stiffness_n_m is None:
            raise ConfigError(f"catalog: linear drive {d.name!r} has no axial_stiffness "
                              f"(needed by the accuracy model)")
        k = d.axial_stiffness_n_m
        return (0.0, 0.0, k, k, k)

    gears = np.array([gear_row(g) for g in catalogs.gears]).T \
        if JointType.R in types else np.zeros((5, 0))
    drives = np.array([drive_row(d) for d in catalogs.linear_drives]).T \
        if JointType.P in types else np.zeros((5, 0))
    return gears, drives


def tube_loads(space) -> tuple[TubeLoad, ...]:
    out = []
    for m, i in enumerate(space.tube_links):
        own = space.tube_quantity_columns(m)                  # the tube's own mass terms in c
        out.append(TubeLoad(i, space.tube_rot[m], space.geometry.tube_length(i), own))
    return tuple(out)


class AccuracyEvaluator:
    """Builds the model once per regressor stack; `__call__` gives the constraint columns and
    the worst deviation of a population block."""

    def __init__(self, stack, space, settings, aug, torque_rows=None):
        self.space, self.accuracy = space, settings.accuracy or Accuracy()
        self.stack, self.aug = stack, aug
        # (row_of (N, n), row_sign (N, n)): sample t of joint j is row row_of[t, j] of loop 3's
        # signed torque rows, times row_sign[t, j]; lets __call__ reuse loop 3's torque product
        self.torque_rows = torque_rows
        if stack.phi_wrench is None:
            raise ConfigError("the accuracy model needs a regressor stack with wrenches")
        mat = space.catalogs.tubes.material(settings.material)
        if mat.youngs_modulus_pa is None or mat.shear_modulus_pa is None:
            raise ConfigError(f"catalog: material {mat.name!r} needs youngs_modulus and "
                              f"shear_modulus for the accuracy model")
        self.youngs = mat.youngs_modulus_pa
        self.gear_tab, self.drive_tab = curve_tables(space.catalogs, space.types)
        self.model = ToolDeflection(stack, aug, tube_loads(space), mat.youngs_modulus_pa,
                                    mat.shear_modulus_pa, space.payload_delta, settings.dtype)
        acc = self.accuracy
        self.need_payload = acc.max_payload_deviation_m is not None
        self.inertia = None
        if acc.min_natural_frequency_hz is not None:
            r = inertia_regressor(stack.chain, stack.rho, stack.q) @ aug      # N x n x n_cc
            self.inertia = np.ascontiguousarray(r.transpose(1, 0, 2).reshape(-1, r.shape[2]),
                                                dtype=settings.dtype)       # n N x n_cc
        names = []
        if acc.max_deviation_m is not None:
            names.append("deviation")
        if self.need_payload:
            names.append("payload_deviation")
        if self.inertia is not None:
            names += [f"natural_frequency{j + 1}" for j in range(space.n)]
        self.names = tuple(names)

    def curves(self, X) -> list[np.ndarray]:
        """(t1, t2, k1, k2, k3), each (n, P), of the designs X."""
        sp = self.space
        tr = np.asarray(X)[:, 1:2 * sp.n:2].T
        out = np.empty((5, sp.n, tr.shape[1]))
        for j, t in enumerate(sp.types):
            out[:, j] = (self.gear_tab if t is JointType.R else self.drive_tab)[:, tr[j]]
        return list(out)

    def sections(self, tubes):
        """(1 / (E A), 1 / (E I)) per tube and design; I = W_bend R."""
        inertia = tubes["w_bend"] * tubes["R"]
        return 1 / (self.youngs * tubes["area"]), 1 / (self.youngs * inertia)

    def deflection(self, X, c, tubes, payload=None):
        inv_ea, inv_ei = self.sections(tubes)
        return self.model.evaluate(c, self.curves(X), inv_ea, inv_ei,
                                   payload=self.need_payload if payload is None else payload)

    def __call__(self, X, c, tubes, tau_rows=None):
        """-> (G columns (P, k), worst deviation (P,) in m). tau_rows: loop 3's signed torque
        rows (n, rows, P) of these designs, reused instead of a second torque product."""
        inv_ea, inv_ei = self.sections(tubes)
        torques = None
        if tau_rows is not None and self.torque_rows is not None:
            torques = (tau_rows, *self.torque_rows)
        worst, worst_pl = self.model.worst(c, self.curves(X), inv_ea, inv_ei, self.need_payload,
                                           torques=torques)
        acc, cols = self.accuracy, []
        if acc.max_deviation_m is not None:
            cols.append(worst / acc.max_deviation_m - 1)
        if self.need_payload:
            cols.append((worst_pl if worst_pl is not None else np.zeros_like(worst))
                        / acc.max_payload_deviation_m - 1)
        if self.inertia is not None:
            k1 = self.curves(X)[2]                                         # n x P
            n, p = self.space.n, c.shape[1]
            j_load = (self.inertia @ c.astype(self.inertia.dtype)).reshape(n, -1, p).max(axis=1)
            omega2 = (2 * np.pi * acc.min_natural_frequency_hz) ** 2
            cols += list(omega2 * j_load.astype(np.float64) / k1 - 1)
        g = np.stack(cols, axis=1) if cols else np.zeros((c.shape[1], 0))
        return g, worst


def _worst(dx) -> np.ndarray:
    """max over samples of |dx| (dx: N x 3 x P) -> (P,) float64."""
    sq = np.einsum("tap,tap->tp", dx, dx)
    return np.sqrt(sq.max(axis=0).astype(np.float64))


def design_report(evaluator: AccuracyEvaluator, genome):
    """The `AccuracyReport` of one design (genome) of this evaluator's problem."""
    from ..stiffness.report import accuracy_report

    sp = evaluator.space
    X = np.asarray([genome], dtype=np.int64)
    tubes = sp.tube_properties(X)
    c = np.append(sp.quantities(X, tubes=tubes)[:, 0], 1.0)
    inv_ea, inv_ei = evaluator.sections(tubes)
    back = np.zeros(sp.n)
    for j, t in enumerate(sp.types):
        if t is JointType.R:
            g = sp.catalogs.gears[X[0, 2 * j + 1]]
            back[j] = g.backlash_rad or 0.0
    acc = evaluator.accuracy
    return accuracy_report(evaluator.model, evaluator.stack, evaluator.aug, c, [x[:, 0] for x in evaluator.curves(X)],
                           inv_ea[:, 0], inv_ei[:, 0], back, sp.types,
                           (acc.encoder_revolute_rad, acc.encoder_prismatic_m))
