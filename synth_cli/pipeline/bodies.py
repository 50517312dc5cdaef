"""The bodies between the loops: loop 2's clearance as loop 3's radius budgets, and the final
design's bodies and clearances with the selected tube radii (for the results)."""

from __future__ import annotations

import numpy as np

from ..bodies import RobotBodies, radius_budgets, with_radii

CLEARANCE_TOLERANCE_M = 1e-6


def _bodies(task, cand) -> RobotBodies:
    return RobotBodies(cand.chain, task.bodies, task.payload.com_m)


def candidate_budgets(task, cand):
    """(budgets, nominal radii by body) of a loop-2 candidate; (None, None) when unchecked."""
    if cand.check.clearances is None:
        return None, None
    bodies = _bodies(task, cand)
    budgets = radius_budgets(bodies, cand.check.clearances, task.environment.safety_distance_m)
    return budgets, dict(zip(bodies.names, bodies.radii))


def final_bodies(task, cand, space, genome) -> dict | None:
    """The final design's bodies (tube links with the selected outer radius) and, per checked
    pair, the smallest clearance over the trajectory and its sample; None when unchecked."""
    bodies = _bodies(task, cand)
    big_r = space.tube_properties(np.asarray([genome]))["R"][:, 0]
    radii = {f"link{i + 1}": float(r) for i, r in zip(space.tube_links, big_r)}
    radii = {k: v for k, v in radii.items() if k in bodies.names}
    listing = [{"name": b.name, "kind": b.kind.value, "links": list(b.links),
                "radius_m": radii.get(b.name, b.radius_m), "length_m": b.length_m}
               for b in bodies.bodies]
    if cand.check.clearances is None:
        return {"bodies": listing, "pairs": [], "min_m": np.zeros(0),
                "sample": np.zeros(0), "ok": True, "worst": None}
    final = with_radii(cand.check.clearances, bodies, radii)
    low = final.minimum()
    sample = final.values.argmin(axis=0) if len(final) else np.zeros(0, dtype=int)
    worst = final.worst()
    ok = worst is None or worst[2] >= task.environment.safety_distance_m - \
        CLEARANCE_TOLERANCE_M
    return {"bodies": listing, "pairs": [list(p) for p in final.labels], "min_m": low,
            "sample": sample.astype(float), "ok": ok, "worst": worst}
