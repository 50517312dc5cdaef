"""Loop 3 keeps loop 2's clearance: for every checked pair that involves a body whose size
loop 3 chooses (a link tube; with drive bodies, a drive housing), the sum of the two bodies'
radii must fit the pair's budget from loop 2 (its smallest axis distance along the
trajectory minus the safety distance; `synth_cli.bodies.radius_budgets`). The other side of
a pair is a body of fixed (nominal) radius, an obstacle, the floor or the installation space.

Radius of each side, per design:
- a tube link: the tube's outer radius R;
- drive j: the housing envelope's radius R_j plus max(0, L_j - L0) / 2, where L_j is the
  envelope's length (`DesignSpace.housings`) and L0 the length of the drive capsule the
  budget was measured with: the capsule of length L_j lies within R_j + max(0, L_j - L0) / 2
  of the measured axis segment (same centre and axis), so the row is conservative for a
  longer housing and exact in the radius for one no longer than L0;
- any other body: its nominal radius (a constant of the row).
As GA constraints G = (r_a + r_b) / budget - 1 <= 0: linear in the tube and housing radii
(and in the housing lengths beyond L0). A design that satisfies every row clears every such
pair by the safety distance with its real sizes on every sample (the final check,
`pipeline.bodies.final_bodies`, recomputes it)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class RadiusLimits:
    names: tuple[str, ...]      # "clearance:<body>/<other>"
    tube_a: np.ndarray          # (K,) index into the design space's tubes, -1: no tube
    tube_b: np.ndarray
    fixed_m: np.ndarray         # (K,) radii of the bodies of the pair loop 3 does not size
    max_m: np.ndarray           # (K,) budget
    drive_a: np.ndarray | None = None   # (K,) 0-based joint whose drive is the body, -1: none
    drive_b: np.ndarray | None = None
    length_a: np.ndarray | None = None  # (K,) the drive capsule's length in loop 2 (L0)
    length_b: np.ndarray | None = None

    @property
    def drives(self) -> bool:
        """Whether any row involves a drive housing (then `constraints` needs `housings`)."""
        return self.drive_a is not None

    def constraints(self, big_r: np.ndarray, housings=None) -> np.ndarray:
        """G (P x K) from the tube outer radii (n_tubes x P) and, when rows involve drives,
        the housing envelopes (radius, length), each n x P (`DesignSpace.housings`)."""
        p = big_r.shape[1]
        pad = np.vstack([big_r, np.zeros((1, p))])  # index -1 -> 0
        total = pad[self.tube_a] + pad[self.tube_b] + self.fixed_m[:, None]
        if self.drives:
            radius, length = (np.vstack([h, np.zeros((1, p))]) for h in housings)
            for idx, l0 in ((self.drive_a, self.length_a), (self.drive_b, self.length_b)):
                # index -1: radius 0 and length 0 <= l0 = 0, so nothing is added
                total = total + radius[idx] + np.maximum(length[idx] - l0[:, None], 0) / 2
        return (total / self.max_m[:, None] - 1).T


def _drive_index(name: str | None, n: int) -> int:
    if name and name.startswith("drive") and name[5:].isdigit() and 1 <= int(name[5:]) <= n:
        return int(name[5:]) - 1
    return -1


def radius_limits(budgets, radii: dict[str, float], tube_links,
                  n_joints: int = 0) -> RadiusLimits | None:
    """The limits of the pairs with at least one body loop 3 sizes: body 'link<k>' carries
    the tube of 0-based link k - 1 when that link has one; body 'drive<j>' (j <= n_joints)
    is joint j's drive housing."""
    tubes = {f"link{i + 1}": t for t, i in enumerate(tube_links)}
    rows = []
    for b in budgets:
        ta, tb = tubes.get(b.body, -1), tubes.get(b.other, -1) if b.other else -1
        da, db = _drive_index(b.body, n_joints), _drive_index(b.other, n_joints)
        if ta < 0 and tb < 0 and da < 0 and db < 0:
            continue  # nothing loop 3 chooses
        fixed = (radii[b.body] if ta < 0 and da < 0 else 0.0) + (
            radii[b.other] if b.other and tb < 0 and db < 0 else 0.0)
        label = b.against or b.other or "environment"
        rows.append((f"clearance:{b.body}/{label}", ta, tb, fixed,
                     max(b.max_radius_sum_m, 1e-9), da, db,
                     b.body_length_m if da >= 0 else 0.0,
                     b.other_length_m if db >= 0 else 0.0))
    if not rows:
        return None
    names = tuple(r[0] for r in rows)
    _, ta, tb, fixed, top, da, db, la, lb = (np.array(c) for c in zip(*rows))
    drives = bool((da >= 0).any() or (db >= 0).any())
    return RadiusLimits(names, ta, tb, fixed, top,
                        *((da, db, la.astype(float), lb.astype(float)) if drives
                          else (None,) * 4))
