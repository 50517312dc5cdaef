"""Loop 3 keeps loop 2's clearance: for every checked pair that involves a body whose size
loop 3 chooses (a link tube; with drive bodies, a drive housing), the sum of the two bodies'
radii must fit the pair's budget from loop 2 (its smallest axis distance along the
trajectory minus the safety distance; `synth_cli.bodies.radius_budgets`). The other side of
a pair is a body of fixed (nominal) radius, an obstacle, the floor or the installation space.

Radius of each side, per design: a tube link the tube's outer radius; drive j its housing
envelope's radius (`DesignSpace.housings`); any other body its nominal radius. A drive's axis
segment is its housing length L_j, so a pair with a drive has one budget per length: measured
on the candidate's trajectory at every envelope length the catalog gives the joint
(`DesignSpace.housing_lengths`, `RadiusBudget.at_lengths`), exact for every design. Budgets
without the measured geometry fall back to the measured budget minus max(0, L_j - L0) / 2
(L0 the length measured with: the longer capsule lies within that of the measured one).

As GA constraints G = (r_a + r_b) / budget - 1 <= 0, linear in the tube and housing radii for
each housing length. A design that satisfies every row clears every such pair by the safety
distance with its real sizes on every sample (the final check,
`pipeline.bodies.final_bodies`, recomputes it; tests/test_selection_housings.py)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MIN_BUDGET_M = 1e-9


@dataclass(frozen=True, eq=False)
class DriveRow:
    """The budgets of row `row` by housing length: table[ia, ib] for the lengths grid_a[ia]
    of drive `joint_a` and grid_b[ib] of drive `joint_b` (-1: that side is no drive, grid
    (0,))."""

    row: int
    joint_a: int
    joint_b: int
    grid_a: np.ndarray
    grid_b: np.ndarray
    table: np.ndarray


@dataclass(frozen=True, eq=False)
class RadiusLimits:
    names: tuple[str, ...]      # "clearance:<body>/<other>"
    tube_a: np.ndarray          # (K,) index into the design space's tubes, -1: no tube
    tube_b: np.ndarray
    fixed_m: np.ndarray         # (K,) radii of the bodies of the pair loop 3 does not size
    max_m: np.ndarray           # (K,) budget (rows with a drive: see drive_rows)
    drive_rows: tuple[DriveRow, ...] = ()

    @property
    def drives(self) -> bool:
        """Whether any row involves a drive housing (then `constraints` needs `housings`)."""
        return bool(self.drive_rows)

    def constraints(self, big_r: np.ndarray, housings=None) -> np.ndarray:
        """G (P x K) from the tube outer radii (n_tubes x P) and, when rows involve drives,
        the housing envelopes (radius, length), each n x P (`DesignSpace.housings`)."""
        p = big_r.shape[1]
        pad = np.vstack([big_r, np.zeros((1, p))])  # index -1 -> 0
        total = pad[self.tube_a] + pad[self.tube_b] + self.fixed_m[:, None]
        budget = np.broadcast_to(self.max_m[:, None], total.shape)
        if self.drive_rows:
            radius, length = housings
            budget = budget.copy()
            for d in self.drive_rows:
                ia = _index(d.grid_a, length[d.joint_a]) if d.joint_a >= 0 else 0
                ib = _index(d.grid_b, length[d.joint_b]) if d.joint_b >= 0 else 0
                budget[d.row] = d.table[ia, ib]
                total[d.row] += sum(radius[j] for j in (d.joint_a, d.joint_b) if j >= 0)
        return (total / np.maximum(budget, MIN_BUDGET_M) - 1).T


def _index(grid, lengths):
    """Index of each length in the sorted grid (the first entry >= it)."""
    k = np.searchsorted(grid, lengths - 1e-12)
    if (k >= len(grid)).any():
        raise ValueError("a housing length outside the budget table's lengths")
    return k


def _drive_index(name: str | None, n: int) -> int:
    if name and name.startswith("drive") and name[5:].isdigit() and 1 <= int(name[5:]) <= n:
        return int(name[5:]) - 1
    return -1


def _table(b, da, db, housing_lengths):
    """(grid_a, grid_b, budgets) of budget b with drive sides da, db."""
    grid_a = np.asarray(housing_lengths[da], float) if da >= 0 else np.zeros(1)
    grid_b = np.asarray(housing_lengths[db], float) if db >= 0 else np.zeros(1)
    table = b.at_lengths(grid_a, grid_b)
    if table is None:  # measured at one length: conservative for longer housings
        table = (b.max_radius_sum_m
                 - (np.maximum(grid_a - b.body_length_m, 0)[:, None] if da >= 0 else 0) / 2
                 - (np.maximum(grid_b - b.other_length_m, 0)[None, :] if db >= 0 else 0) / 2)
    return grid_a, grid_b, np.broadcast_to(table, (len(grid_a), len(grid_b)))


def radius_limits(budgets, radii: dict[str, float], tube_links, n_joints: int = 0,
                  housing_lengths=None) -> RadiusLimits | None:
    """The limits of the pairs with at least one body loop 3 sizes: body 'link<k>' carries
    the tube of 0-based link k - 1 when that link has one; body 'drive<j>' (j <= n_joints) is
    joint j's drive housing, whose envelope lengths are housing_lengths[j - 1]."""
    tubes = {f"link{i + 1}": t for t, i in enumerate(tube_links)}
    if housing_lengths is None:
        n_joints = 0
    rows, drive_rows = [], []
    for b in budgets:
        ta, tb = tubes.get(b.body, -1), tubes.get(b.other, -1) if b.other else -1
        da, db = _drive_index(b.body, n_joints), _drive_index(b.other, n_joints)
        if ta < 0 and tb < 0 and da < 0 and db < 0:
            continue  # nothing loop 3 chooses
        fixed = (radii[b.body] if ta < 0 and da < 0 else 0.0) + (
            radii[b.other] if b.other and tb < 0 and db < 0 else 0.0)
        if da >= 0 or db >= 0:
            drive_rows.append(DriveRow(len(rows), da, db, *_table(b, da, db, housing_lengths)))
        rows.append((f"clearance:{b.body}/{b.against or b.other or 'environment'}", ta, tb,
                     fixed, b.max_radius_sum_m))
    if not rows:
        return None
    names = tuple(r[0] for r in rows)
    _, ta, tb, fixed, top = (np.array(c) for c in zip(*rows))
    return RadiusLimits(names, ta, tb, fixed.astype(float), top.astype(float),
                        tuple(drive_rows))
