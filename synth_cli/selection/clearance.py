"""Loop 3 keeps loop 2's clearance: for every checked pair that involves a link tube, the
sum of the radii (tube outer radius for a tube link, the body's nominal radius otherwise)
must fit the pair's budget from loop 2 (its smallest axis distance along the trajectory minus
the safety distance; `synth_cli.bodies.radius_budgets`). Linear in the tube outer radii; as
GA constraints G = (r_a + r_b) / budget - 1 <= 0."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class RadiusLimits:
    names: tuple[str, ...]      # "clearance:<body>/<other>"
    tube_a: np.ndarray          # (K,) index into the design space's tubes, -1: no tube
    tube_b: np.ndarray
    fixed_m: np.ndarray         # (K,) radii of the non-tube bodies of the pair
    max_m: np.ndarray           # (K,) budget

    def constraints(self, big_r: np.ndarray) -> np.ndarray:
        """G (P x K) from the tube outer radii (n_tubes x P)."""
        p = big_r.shape[1]
        pad = np.vstack([big_r, np.zeros((1, p))])  # index -1 -> 0
        total = pad[self.tube_a] + pad[self.tube_b] + self.fixed_m[:, None]
        return (total / self.max_m[:, None] - 1).T


def radius_limits(budgets, radii: dict[str, float], tube_links) -> RadiusLimits | None:
    """The limits of the pairs with at least one tube link; body 'link<k>' carries the tube
    of 0-based link k - 1 when that link has one."""
    tubes = {f"link{i + 1}": t for t, i in enumerate(tube_links)}
    rows = []
    for b in budgets:
        ta, tb = tubes.get(b.body, -1), tubes.get(b.other, -1) if b.other else -1
        if ta < 0 and tb < 0:
            continue  # nothing loop 3 chooses
        fixed = (radii[b.body] if ta < 0 else 0.0) + (
            radii[b.other] if b.other and tb < 0 else 0.0)
        rows.append((f"clearance:{b.body}/{b.other or 'environment'}", ta, tb, fixed,
                     max(b.max_radius_sum_m, 1e-9)))
    if not rows:
        return None
    names, ta, tb, fixed, top = zip(*rows)
    return RadiusLimits(tuple(names), np.array(ta), np.array(tb), np.array(fixed),
                        np.array(top))
