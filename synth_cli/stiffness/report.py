"""The accuracy figures of one design along its trajectory (what the results file stores).

deviation: |dx(t)| of the elastic tool deviation, total and its gear and link parts, and the
payload-induced part; the worst sample and the translational tool stiffness there (N/m along
its weakest direction); each joint's natural-frequency estimate sqrt(K1 / J_load) / 2 pi with
J_load = max_t M_jj(q(t)); the encoder error bound max_t || |J_v| e ||; the backlash bound
max_t || |J_v| b || of planetary gears at joints whose torque changes sign, and its share of
deviation + backlash.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import inertia_regressor


@dataclass(frozen=True, eq=False)
class AccuracyReport:
    deviation_m: np.ndarray          # N, total elastic deviation |dx_gear + dx_link|
    gear_m: np.ndarray               # N, |dx_gear|
    link_m: np.ndarray               # N, |dx_link|
    payload_m: np.ndarray            # N, |payload-induced part|
    worst_sample: int
    tool_stiffness_n_m: float        # at the worst sample, along the weakest direction
    weakest_direction: np.ndarray    # 3, unit vector (world)
    natural_frequency_hz: np.ndarray  # n
    encoder_error_m: float
    backlash_m: float
    backlash_share: float

    @property
    def max_deviation_m(self) -> float:
        return float(self.deviation_m[self.worst_sample])


def encoder_bound(jv, types, revolute_rad, prismatic_m) -> float:
    """max over samples of || |J_v| e ||_2 (jv: N x 3 x n)."""
    e = np.array([revolute_rad if t.value == "R" else prismatic_m for t in types])
    return float(np.linalg.norm(np.abs(jv) @ e, axis=1).max())


def accuracy_report(model, stack, aug, c, curves, inv_ea, inv_ei, backlash_rad,
                    types, encoder=(7 / 3600 * np.pi / 180, 10e-6)) -> AccuracyReport:
    """One design: c (n_cc,), curves (5 x n), inv_ea / inv_ei (n_tubes,), backlash_rad (n,),
    0 where the gear has none; model: the ToolDeflection of its stack."""
    c = np.asarray(c, dtype=float).reshape(-1, 1)
    cv = [np.asarray(x, dtype=float).reshape(-1, 1) for x in curves]
    ea = np.asarray(inv_ea, dtype=float).reshape(-1, 1)
    ei = np.asarray(inv_ei, dtype=float).reshape(-1, 1)
    d = model.evaluate(c, cv, ea, ei, payload=True)
    dev = np.linalg.norm(d.total[..., 0], axis=1)
    worst = int(np.argmax(dev))
    tau = d.torque[:, :, 0]
    comp = model.tool_compliance(worst, tau[worst], [x[:, 0] for x in cv], ea[:, 0], ei[:, 0])
    w, v = np.linalg.eigh(comp)
    j_load = (inertia_regressor(stack.chain, stack.rho, stack.q) @ (aug @ c[:, 0])).max(axis=0)
    k1 = cv[2][:, 0]
    with np.errstate(divide="ignore"):
        freq = np.where(j_load > 0, np.sqrt(k1 / np.where(j_load > 0, j_load, 1)) / (2 * np.pi),
                        np.inf)
    flips = (tau.max(axis=0) > 0) & (tau.min(axis=0) < 0)
    b = np.where(flips, np.asarray(backlash_rad, dtype=float), 0.0)
    jv = model.kin.jv
    backlash = float(np.linalg.norm(np.abs(jv) @ b, axis=1).max())
    total = dev[worst] + backlash
    return AccuracyReport(
        deviation_m=dev, gear_m=np.linalg.norm(d.gear[..., 0], axis=1),
        link_m=np.linalg.norm(d.link[..., 0], axis=1),
        payload_m=np.linalg.norm(d.payload[..., 0], axis=1), worst_sample=worst,
        tool_stiffness_n_m=float(1 / w[-1]), weakest_direction=v[:, -1],
        natural_frequency_hz=freq, encoder_error_m=encoder_bound(jv, types, *encoder),
        backlash_m=backlash, backlash_share=float(backlash / total) if total > 0 else 0.0)
