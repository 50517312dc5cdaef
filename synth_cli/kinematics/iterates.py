"""What an infeasible structure's reason says about its bodies when IPOPT found no feasible
design from any start: the clearance of IPOPT's last iterates at the keypoints.

Loop 2's NLP requires every checked clearance >= safety distance + `NLP_MARGIN_M` at the
keypoints (`kinematics/clearance.py` `nlp_clearance_m`); screened starts clear the safety
distance there, so a run can end infeasible at its clearance rows. `clearance_note` names,
over the runs whose last iterate has a keypoint clearance below that bound, the one that
came closest to it: its tightest pair (the two bodies, or a body and the obstacle, floor or
installation space), the keypoint's time and the clearance.
"""

from __future__ import annotations

import numpy as np

from .clearance import nlp_clearance_m

TOLERANCE_M = 1e-6  # IPOPT's accepted constraint violation is far smaller


def clearance_note(problem, runs) -> str:
    """'; k of N runs end with ... the closest: <body> / <other> at t = ... s (clearance
    ... mm)' for the (record, x) `runs` of one structure; empty when nothing is
    checked or every last iterate keeps the NLP's clearance bound."""
    if not runs or not problem.rowfns.checks_clearance:
        return ""
    bound = nlp_clearance_m(problem.environment)
    short, best = 0, None
    for _, x in runs:
        rho, _, kq, _, _ = problem.unpack(np.asarray(x, float))
        rho = np.clip(rho, problem.rho_lo, problem.rho_hi)
        worst = problem.rowfns.clearances(kq, rho).worst()
        if worst is None or not np.isfinite(worst[2]) or worst[2] >= bound - TOLERANCE_M:
            continue
        short += 1
        if best is None or worst[2] > best[2]:
            best = worst
    if best is None:
        return ""
    (body, other), k, value = best
    return (f"; {short} of {len(runs)} runs end with a keypoint clearance below the NLP's "
            f"{bound * 1000:.1f} mm, the closest: {body} / {other} at t = "
            f"{problem.kp.t_s[k]:.3f} s (clearance {value * 1000:.1f} mm)")
