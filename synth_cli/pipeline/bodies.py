"""The bodies between the loops: loop 2's clearance as loop 3's radius budgets, the selected
design's body sizes for the next round of loop 2, and the final design's bodies and
clearances with its real sizes on every sample (for the results).

Real sizes of a selected design (`selected_sizes`): a link with a tube has the tube's outer
radius; a drive body (when the task has drive bodies) is the envelope of the motor's and the
transmission's housing cylinders, both centred at O_j on the joint axis (the placement loop 3's
inertia uses): radius max(D_motor, D_trans) / 2, length max(L_motor, L_trans). Every other
body keeps its nominal size (`task.bodies`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..bodies import RobotBodies, frames_at, radius_budgets


def _bodies(task, cand) -> RobotBodies:
    return RobotBodies(cand.chain, task.bodies, task.payload.com_m)


def _endpoints(bodies: RobotBodies, cand):
    """The bodies' world endpoints (a, b) on every sample of the candidate's trajectory
    (the structure's shared model, `canonical_model`: the same bits as the chain's own)."""
    from ..regressors.stack import canonical_model

    model, shift = canonical_model(cand.chain)
    return bodies.endpoints(*frames_at(model, cand.q + shift, cand.rho_vector))


def candidate_budgets(task, cand):
    """(budgets, radii by body) of a loop-2 candidate found with `task`'s bodies (the
    nominal ones, or a round's selected sizes); (None, None) when unchecked. With drive
    bodies the budgets carry the candidate's axis segments, so loop 3 measures the drive
    pairs at every housing length (`synth_cli.bodies.budgets`)."""
    if cand.check.clearances is None:
        return None, None
    bodies = _bodies(task, cand)
    endpoints = None
    if any(b.kind.value == "drive" for b in bodies.bodies):  # budgets by housing length
        endpoints = _endpoints(bodies, cand)
    budgets = radius_budgets(bodies, cand.check.clearances, task.environment.safety_distance_m,
                             endpoints, task.environment)
    return budgets, dict(zip(bodies.names, bodies.radii))


def selected_sizes(task, space, genome) -> tuple[tuple[str, float, float], ...]:
    """(name, radius_m, length_m) of the bodies whose size the selection decides: the tube
    links and, when the task has drive bodies, the drives (length 0 for links)."""
    x = np.asarray([genome])
    big_r = space.tube_properties(x)["R"][:, 0]
    sizes = [(f"link{i + 1}", float(r), 0.0) for i, r in zip(space.tube_links, big_r)]
    if task.bodies.drive_radius_m > 0:
        radius, length = space.housings(x)
        sizes += [(f"drive{j + 1}", radius[j, 0], length[j, 0]) for j in range(space.n)]
    return tuple((name, float(r), float(length)) for name, r, length in sizes)


def with_sizes(task, sizes):
    """`task` whose bodies have these sizes (loop 2's rounds 2 and 3)."""
    return dataclasses.replace(task, bodies=dataclasses.replace(task.bodies, sizes_m=sizes))


def real_clearances(task, cand, sizes):
    """(bodies, Clearances on every sample) of a candidate with the bodies of `sizes`,
    recomputed from its joint trajectory (the candidate's chain and q)."""
    bodies = _bodies(with_sizes(task, sizes), cand)
    return bodies, bodies.clearances(*_endpoints(bodies, cand), task.environment)


def final_bodies(task, cand, space, genome) -> dict:
    """The final design's bodies with its real sizes (`selected_sizes`) and, per checked
    pair, the smallest clearance over all samples (recomputed with those sizes) and its
    sample; ok: every pair clears by the safety distance."""
    sizes = selected_sizes(task, space, genome)
    bodies = _bodies(with_sizes(task, sizes), cand)
    listing = [{"name": b.name, "kind": b.kind.value, "links": list(b.links),
                "radius_m": b.radius_m, "length_m": b.length_m} for b in bodies.bodies]
    if cand.check.clearances is None:
        return {"bodies": listing, "pairs": [], "min_m": np.zeros(0),
                "sample": np.zeros(0), "ok": True, "worst": None}
    _, final = real_clearances(task, cand, sizes)
    low = final.minimum()
    sample = final.values.argmin(axis=0) if len(final) else np.zeros(0, dtype=int)
    worst = final.worst()
    ok = worst is None or worst[2] >= task.environment.check_bound_m
    return {"bodies": listing, "pairs": [list(p) for p in final.labels], "min_m": low,
            "sample": sample.astype(float), "ok": ok, "worst": worst}
