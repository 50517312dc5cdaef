"""One IPOPT run of loop 2 from one start, with the clearance rows as an active set.

With every clearance row of every keypoint bounded from the first iteration, IPOPT needed
2-3 times the iterations and ran into its iteration cap from most starts, also where no row
was near its bound at the end (docs/performance.md: the SCARA example's S4RPPR1 from one
start cycled for 150 iterations at clearances far from their bounds; with the rows' bounds
removed it converged in 47-102 iterations, and with a smooth stand-in for the segment
distance the iterations were as without rows). The clamped closed-form segment distance is
C1, but its second derivatives jump where the closest points switch between the interior and
the ends of the segments, and every row's barrier term feeds them into the Newton steps.

So a start is solved in steps, each an IPOPT solve, and a result is accepted only when every
clearance row of the full NLP holds at it:
1. the NLP without clearance rows (`Loop2Problem.nlp_free`) from the start; or, when earlier
   starts of the structure needed rows (`known`, multistart.py), the NLP with those rows:
   the structures whose optimum without rows collides (mostly 2+ prismatic joints) then skip
   a solve that would collide again and one round per start;
2. every clearance row is evaluated at the result; when none is violated (by more than
   IPOPT's constraint tolerance), the result satisfies the full NLP, and since the rows that
   were left out hold there it is a KKT point of the full NLP as well: done;
   The pairs left out are checked along the whole trajectory as well (bodies/sweep.py:
   the pairs an exact check of every sample finds, exact distances only where needed): a
   pair closer than the safety distance plus half the NLP margin there,
   e.g. two links that passed through each other between keypoints while no row bounded
   them, joins the active set as in 3.
3. otherwise every row (pair, or body and obstacle part) that comes within
   ACTIVATION_BAND_M of its bound at any keypoint joins the active set at every keypoint
   (the set only grows), and the NLP with only the active rows (`Loop2Problem.nlp_rows`,
   built once per set) is solved again from the start (collision-free at the keypoints:
   screened); back to 2, at most ROUNDS times; then once more with every row (the full NLP,
   `Loop2Problem.nlp`), whose IPOPT status is the start's. In `nlp_rows` an active pair of
   bodies, or of a body and a box obstacle, is a separating plane per keypoint
   (kinematics/separation.py: exact and smooth; its variables start at the closest points and
   are dropped from the result), not the kinked distance row or the conservative ball cover:
   with those rows the solve ran into the iteration cap from 2-5 of 8 starts of the costly
   SCARA structures (the line search stalled at the kinks). The rows of a pair that was a
   plane count as holding in 2 (the plane is exact and PLANE_SLACK_M covers IPOPT's
   tolerance), so such a result is a KKT point of the full NLP with the planes in place of
   those rows.
Planes only at the keypoints where a pair comes close (its row, or nothing, at the others)
cost more iterations or rounds than the smaller systems saved (docs/performance.md
"Separating planes only at some keypoints"; the switch for it was removed again).
A step that does not converge ends the start with its status. From the start, not from the
colliding result: from there IPOPT pushed each keypoint out on its nearest side, so the links
passed through each other between keypoints (every such optimum failed the full-trajectory
check), and the squared distance has no gradient where two axes meet. The full-trajectory
check (`ik.check_trajectory`, exact distances) follows for every converged start as before.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .. import interrupts
from ..bodies import frames_at
from ..bodies.sweep import pairs_below
from .clearance import NLP_MARGIN_M
from .ik import trajectory_q
from .nlp import Loop2Problem

ROUNDS = 3
_CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass(frozen=True)
class Run:
    status: str  # IPOPT's return status of the last step
    iterations: int  # summed over the steps
    seconds: float
    objective: float
    x: np.ndarray
    steps: int  # IPOPT solves
    active: int  # clearance rows of a keypoint bounded in the last step
    # those rows (bool per row of a keypoint); None: none, or the last step was the full NLP
    rows: np.ndarray | None = None


def _trajectory_pairs(problem: Loop2Problem, kin, x) -> set:
    """Labels of the pairs closer than the safety distance plus half the NLP margin on any
    sample of the whole trajectory at x (empty when the inverse kinematics fails there: the
    candidate's check reports that). Exact clearances only where the answer needs them
    (bodies/sweep.py: the same set as from every sample's exact values)."""
    rho, _, kq, kqd, kqdd = problem.unpack(x)
    rho = np.clip(rho, problem.rho_lo, problem.rho_hi)  # as the candidate's
    q = trajectory_q(problem, kin, rho, kq, kqd, kqdd)
    if not np.all(np.isfinite(q)):
        return set()
    bound = problem.environment.safety_distance_m + NLP_MARGIN_M / 2
    a, b = problem.bodies.endpoints(*frames_at(problem.model, q, rho))
    return pairs_below(problem.bodies, a, b, problem.environment, bound)


def solve_start(problem: Loop2Problem, kin, x0, lbx, ubx, p, *, warm: bool = False,
                known: np.ndarray | None = None) -> Run:
    """Steps 1-3 of the module docstring from x0 (`warm`: the warm solvers, for starts at
    an earlier optimum; kin: the problem's `BatchKinematics`). `known` (bool per clearance
    row of a keypoint): rows that earlier starts of the structure needed; with any, step 1
    solves the NLP with them (`nlp_rows`) instead of the NLP without rows."""
    its, seconds, steps = 0, 0.0, 0

    def step(solver, x, lo, hi, planes=()):
        nonlocal its, seconds, steps
        t0 = time.perf_counter()
        lx, ux = lbx, ubx
        if planes:  # the planes' variables follow x (kinematics/separation.py)
            w0 = problem.rowfns.plane_x0(x, planes)
            x = np.concatenate([x, w0])
            n_only = np.tile(np.r_[1.0, 1.0, 1.0, np.inf], w0.size // 4)
            lx, ux = np.concatenate([lbx, -n_only]), np.concatenate([ubx, n_only])
        sol = solver(x0=x, lbx=lx, ubx=ux, lbg=lo, ubg=hi, p=p)
        interrupts.check()  # IPOPT ends a solve on a stop signal and swallows it
        seconds += time.perf_counter() - t0
        stats = solver.stats()
        its += int(stats["iter_count"])
        steps += 1
        return (stats["return_status"], np.asarray(sol["x"]).ravel()[:problem.nx],
                float(sol["f"]))

    nc = problem.rowfns.n_clearance
    active = np.zeros(nc, dtype=bool)  # rows of a keypoint, bounded at every keypoint
    full = False
    if nc and known is not None and known.any():
        active |= known
        solver, lbg, ubg, planes = problem.nlp_rows(tuple(np.flatnonzero(active)), warm)
        status, x, f = step(solver, x0, lbg, ubg, planes)
    else:
        free, _, lbg, ubg = problem.nlp_free  # built first: the others only when needed
        status, x, f = step(problem.warm_solver_free if warm else free, x0, lbg, ubg)
        planes = ()
    if not nc:
        return Run(status, its, seconds, f, x, steps, 0)
    tol = problem.task.solver.constr_viol_tol
    threshold = problem.rowfns.clearance_thresholds
    for k in range(ROUNDS + 1):
        if status not in _CONVERGED:
            break
        values = np.asarray(problem.rowfns.clearance_values(x)).ravel()
        near = (~(values >= threshold)).reshape(problem.m, nc).any(axis=0)
        # the rows of the pairs that were planes hold (the planes are exact, and their slack
        # covers IPOPT's tolerance), also where a box's ball cover is conservative
        planar = np.tile(np.isin(problem.rowfns.plane_unit_of_row, planes), problem.m)
        if np.all((values >= -tol) | planar):  # every row holds at the keypoints (not NaN)
            # a pair left out may pass through its partner between keypoints
            close = _trajectory_pairs(problem, kin, x)
            extra = np.array([lab in close for lab in problem.rowfns.clearance_labels]) & ~active
            if not extra.any():
                break
            near = near | extra
        if k == ROUNDS or not np.any(near & ~active):  # every row bounded, IPOPT decides
            active[:], full = True, True
            solver, _, lo, hi = problem.nlp
            solver, planes = problem.warm_solver if warm else solver, ()
        else:
            active |= near
            solver, lo, hi, planes = problem.nlp_rows(tuple(np.flatnonzero(active)), warm)
        status, x, f = step(solver, x0, lo, hi, planes)
    return Run(status, its, seconds, f, x, steps, int(active.sum()), None if full else active)
