"""Loop 2's clearance as radius budgets for loop 3 (`synth_cli.selection.clearance`).

A checked pair's budget is the largest sum of its two radii that keeps the safety distance on
every sample: its smallest axis distance (the distance of the axis segments, or of a body's
axis segment to the obstacle, floor or installation-space boundary) minus the safety distance.

The axis segment of a drive body depends on the housing length loop 3 selects (the segment of
length L centred at O_j along z_j). With the measured axis segments (`PairGeometry`), a
budget is measured again at other lengths of its drive(s) (`RadiusBudget.at_lengths`): exact
for any housing length, where a budget measured at one length would not be (a longer segment
may come closer, a shorter one never does).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .robot import Clearances, RobotBodies
from .shapes import Environment


@dataclass(frozen=True, eq=False)
class PairGeometry:
    """The axis endpoints a, b (S, nb, 3) of `bodies` on every sample, and the environment."""

    bodies: RobotBodies
    a: np.ndarray
    b: np.ndarray
    environment: Environment | None
    safety_m: float
    _memo: dict = field(default_factory=dict, repr=False)  # loop 3 asks up to 3 times

    def budgets_at(self, body: str, other: str, lengths=(0.0,), other_lengths=(0.0,)
                   ) -> np.ndarray:
        """(len(lengths), len(other_lengths)) budgets of the pair (body, other) (a
        `Clearances` label) with the drive body `body` at each of `lengths` and the drive
        body `other` at each of `other_lengths` (a side that is no drive: as measured, one
        entry)."""
        lengths, other_lengths = (np.asarray(x, float) for x in (lengths, other_lengths))
        key = (body, other, lengths.tobytes(), other_lengths.tobytes())
        if key not in self._memo:
            self._memo[key] = self._budgets_at(body, other, lengths, other_lengths)
        return self._memo[key]

    def _budgets_at(self, body, other, lengths, other_lengths):
        names = self.bodies.names
        a1, b1 = self._segments(names.index(body), lengths)     # (La, S, 3)
        partner = names.index(other) if other in names else None
        if partner is not None:
            a2, b2 = self._segments(partner, other_lengths)     # (Lb, S, 3)
        if partner is None:  # the environment: every length at once
            d = self.bodies.axis_distance(other, a1, b1, self.environment)
            return d.min(axis=-1)[:, None] - self.safety_m
        out = np.empty((len(a1), len(other_lengths)))
        for k in range(len(a1)):  # one length of `body` at a time (memory: Lb x S)
            d = self.bodies.axis_distance(other, a1[k], b1[k], self.environment, a2, b2)
            out[k] = d.min(axis=-1)
        return out - self.safety_m

    def _segments(self, i, lengths):
        """Axis endpoints (L, S, 3) of body i, a drive at each length (the others as
        measured, one row per length)."""
        a, b = self.a[:, i], self.b[:, i]
        body = self.bodies.bodies[i]
        lengths = np.asarray(lengths, float)
        if body.kind.value != "drive" or body.length_m <= 0:
            return (np.broadcast_to(a, (len(lengths),) + a.shape),
                    np.broadcast_to(b, (len(lengths),) + b.shape))
        centre, axis = (a + b) / 2, (b - a) / body.length_m
        half = lengths[:, None, None] / 2
        return centre - half * axis, centre + half * axis


@dataclass(frozen=True, eq=False)
class RadiusBudget:
    """For one checked pair: the largest radius sum (body's radius plus other's, other None
    for the environment) that keeps the safety distance on every sample of the trajectory:
    the smallest axis distance over the samples minus the safety distance. against: the
    pair's other side as `Clearances` labels it (a body, `obstacle <name>`, `floor`,
    `installation space`); body_/other_length_m: a drive capsule's length (its axis segment)
    in that measurement, 0 for the other bodies; geometry: the measurement's axis segments
    (None: the budget is known at the measured lengths only)."""

    body: str
    other: str | None
    max_radius_sum_m: float
    against: str = ""
    body_length_m: float = 0.0
    other_length_m: float = 0.0
    geometry: PairGeometry | None = None

    def at_lengths(self, lengths=(0.0,), other_lengths=(0.0,)) -> np.ndarray | None:
        """Budgets (len(lengths), len(other_lengths)) with the drive(s) of the pair at those
        housing lengths (`PairGeometry.budgets_at`); None without geometry."""
        if self.geometry is None:
            return None
        return self.geometry.budgets_at(self.body, self.against or self.other, lengths,
                                        other_lengths)


def radius_budgets(bodies: RobotBodies, clearances: Clearances, safety_m: float,
                   endpoints=None, environment: Environment | None = None
                   ) -> tuple[RadiusBudget, ...]:
    """Budgets of every pair in `clearances` (computed with `bodies.radii`); with the axis
    endpoints (a, b) those clearances were computed from (and their environment), budgets
    with a drive body can be measured again at other housing lengths."""
    radius = dict(zip(bodies.names, bodies.radii))
    length = {b.name: b.length_m for b in bodies.bodies}
    geometry = None if endpoints is None else PairGeometry(bodies, *endpoints, environment,
                                                           safety_m)
    out = []
    for (body, other), low in zip(clearances.labels, clearances.minimum()):
        partner = other if other in radius else None
        total = radius[body] + (radius[partner] if partner else 0.0)
        out.append(RadiusBudget(body, partner, float(low + total - safety_m), other,
                                length[body], length[partner] if partner else 0.0,
                                geometry))
    return tuple(out)


__all__ = ["PairGeometry", "RadiusBudget", "radius_budgets"]
