"""Loop 2 for one structure: screened (or warm) starts, IPOPT from each, distinct optima, full
IK."""

from __future__ import annotations

import collections
import dataclasses
import logging
import time

import numpy as np

from ..structures import Structure
from ..task.schema import Task
from ..task.trajectory import Trajectory, build_trajectory
from .activeset import solve_start
from .ik import BatchKinematics, check_trajectory, trajectory_ik
from .iterates import clearance_note
from .nlp import Loop2Problem
from .nominal import NominalLinks
from .problems import build_nlp, cached_problem
from .result import (Candidate, KinematicResult, Objectives, ResultStatus, SolverStatus,
                     StartRecord)
from .starts import generate_starts, warm_starts
from .toolframe import realign

log = logging.getLogger(__name__)
# a start begins with the clearance rows earlier starts of the structure needed
# (kinematics/activeset.py; docs/performance.md "Issue 12"); when that gives no feasible
# design, the structure runs again without (the same starts)
CARRY_ROWS = True
CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
DISTINCT = 1e-4  # optima whose four objective values agree to this (relative) are copies


def synthesize(structure: Structure, task: Task, rng: np.random.Generator, *,
               trajectory: Trajectory | None = None,
               links: NominalLinks = NominalLinks(),
               warm_start: tuple[Candidate, ...] = (), carry: bool | None = None
               ) -> KinematicResult:
    """Kinematic dimensional synthesis of one structure; never raises for an infeasible
    structure (the result says why).

    The NLP of (structure, task, trajectory) is built once per process and reused (`links`
    are its parameters). With `warm_start` (earlier candidates of this structure and task),
    IPOPT starts from their solutions only; `rng` is used only when none of them converges
    (then the random multistart runs as without warm starts). `carry`: see CARRY_ROWS."""
    t0 = time.perf_counter()
    rng_state, carried = None if rng is None else rng.bit_generator.state, []
    carry = CARRY_ROWS if carry is None else carry
    traj = trajectory if trajectory is not None else build_trajectory(task)
    problem, kin, build_s = cached_problem(structure, task, traj)
    lbx, ubx = problem.x_bounds()
    link_p = links.vector(problem.n)

    def result(status, reason, candidates=(), records=()):
        if status is ResultStatus.INFEASIBLE and any(carried):
            again = None
            if rng is not None:  # the same starts
                again = np.random.Generator(type(rng.bit_generator)())
                again.bit_generator.state = rng_state
            res = synthesize(structure, task, again, trajectory=traj, links=links,
                             warm_start=warm_start, carry=False)
            return dataclasses.replace(res, build_time_s=build_s,
                                       time_s=time.perf_counter() - t0)
        return KinematicResult(structure.name, status, reason, tuple(candidates),
                               tuple(records), build_s, time.perf_counter() - t0)

    def solve(starts, warm=False, stop=0, infeasible=0
              ) -> list[tuple[StartRecord, np.ndarray]]:
        nonlocal build_s
        if starts:
            build_s += build_nlp(problem)  # not before: a structure without starts skips it
        runs, known = [], None  # clearance rows that earlier starts needed (activeset.py)
        for st in starts:
            if stop and len(runs) == stop and not any(r.status.converged for r, _ in runs) \
                    and len({r.status for r, _ in runs}) == 1:
                break  # the first `stop` starts all failed alike
            if infeasible and sum(r.status is SolverStatus.INFEASIBLE for r, _ in runs) \
                    == infeasible and not any(r.status.converged for r, _ in runs):
                break  # `infeasible` starts ended infeasible before any converged
            x0 = np.clip(problem.pack(st.rho, st.centre, st.q, st.qd, st.qdd, links), lbx, ubx)
            run = solve_start(problem, kin, x0, lbx, ubx, problem.parameters(links, st.sign),
                              warm=warm, known=known if carry else None)
            carried.append(carry and known is not None)
            if run.rows is not None and run.status in CONVERGED:
                known = run.rows if known is None else known | run.rows
            record = StartRecord(SolverStatus.from_ipopt(run.status), run.iterations,
                                 run.seconds, run.objective, st.sign, st.screened)
            runs.append((record, run.x))
        return runs

    runs = solve(warm_starts(problem, warm_start), warm=True) if warm_start else []
    starts, drawn = [], 0
    if not any(r.status.converged for r, _ in runs):
        if warm_start:
            log.info("%s: no warm start converged, random multistart", structure.name)
        starts, drawn = generate_starts(problem, kin, rng, task.solver.starts,
                                        task.solver.fallback_starts)
        if not starts and not runs:
            return result(ResultStatus.INFEASIBLE, f"no start among {drawn} random designs "
                          f"reaches every keypoint inside the limits")
        runs += solve(starts, stop=task.solver.stop_after_failures,
                      infeasible=task.solver.stop_after_infeasible)
    records = [r for r, _ in runs]
    terms = problem.nlp_free[1]  # the same terms as the full NLP's
    converged = sorted((run for run in runs if run[0].status.converged),
                       key=lambda run: run[0].objective)
    if not converged:
        counts = collections.Counter(r.status.value for r in records)
        why = ", ".join(f"{k} x{v}" for k, v in counts.items())
        screened = "" if not starts or starts[0].screened else (
            f"; no start among {drawn} random designs reached every keypoint inside the "
            f"limits")
        return result(ResultStatus.INFEASIBLE, f"IPOPT found no feasible design from "
                      f"{len(runs)} starts ({why}){screened}{_collision_note(problem, starts)}"
                      f"{clearance_note(problem, runs)}",
                      records=records)
    # symmetric copies (mirror images, base yaw + 2 pi) share all objective values
    distinct: list[tuple[StartRecord, np.ndarray]] = []
    seen: list[np.ndarray] = []
    for rec, x in converged:
        values = np.array([float(v) for v in terms(x, link_p)[:4]])
        if not any(np.all(np.abs(values - v) <= DISTINCT * (1 + np.abs(v))) for v in seen):
            distinct.append((rec, x))
            seen.append(values)
    candidates, rejected = [], []
    for rec, x in distinct:
        cand = _candidate(problem, kin, terms, rec, x, links)
        if cand.check.ok:
            candidates.append(cand)
        else:
            rejected.append(cand.check.reason)
        if len(candidates) == task.solver.candidates:
            break
    if not candidates:
        return result(ResultStatus.INFEASIBLE, f"all {len(distinct)} optima fail along the "
                      f"full trajectory: {rejected[0]}", records=records)
    return result(ResultStatus.FEASIBLE, "", candidates, records)


def _collision_note(problem: Loop2Problem, starts) -> str:
    """'; closest: <body> penetrates <other> at t = ... s ...' of the best unscreened start
    when its bodies collide at a keypoint (empty otherwise)."""
    if not starts or starts[0].screened or not problem.rowfns.checks_clearance:
        return ""
    st = starts[0]
    worst = problem.rowfns.clearances(st.q, st.rho).worst()
    safety = problem.environment.safety_distance_m
    if worst is None or worst[2] >= safety:
        return ""
    (body, other), k, value = worst
    return (f"; the least violating start: {body} "
            f"{'penetrates' if value < 0 else 'comes within'} {other} at t = "
            f"{problem.kp.t_s[k]:.3f} s (clearance {value * 1000:.1f} mm)")


def _candidate(problem: Loop2Problem, kin: BatchKinematics, terms, rec: StartRecord,
               x: np.ndarray, links: NominalLinks) -> Candidate:
    rho, centre, kq, kqd, kqdd = problem.unpack(x)
    rho = np.clip(rho, problem.rho_lo, problem.rho_hi)  # IPOPT relaxes bounds by ~1e-8
    x = problem.pack(rho, centre, kq, kqd, kqdd, links)
    q, qd, qdd, js = trajectory_ik(problem, kin, rho, kq, kqd, kqdd)
    # move each joint's zero so that its window is the task's [lo, hi]
    shift = centre - (problem.q_lo + problem.q_hi) / 2
    joints = tuple(dataclasses.replace(j, offset=j.offset + s) if isinstance(j.offset, float)
                   else j for j, s in zip(problem.chain.joints, shift))
    shift = np.where([isinstance(j.offset, float) for j in problem.chain.joints], shift, 0.0)
    q = q - shift
    check = check_trajectory(problem, kin, rho, q, qd, js, rec.det_sign, shift)
    effort, size, velocity, cond, total = (float(v) for v in terms(x, links.vector(problem.n)))
    names = problem.chain.params
    rho_named = tuple(zip(names, (float(v) for v in rho)))
    values = dict(rho_named)
    base_pl = problem.chain.base
    base = tuple((key, float(values[v]) if isinstance(v, str) else float(v))
                 for key, v in (("x", base_pl.x), ("y", base_pl.y), ("z", base_pl.z),
                                ("yaw", base_pl.yaw)))
    transform = base_pl.matrix(values)
    chain = dataclasses.replace(problem.chain, joints=joints, nominal=rho_named,
                                ee=realign(problem.chain.ee, problem.chain, rho, problem.dof))
    return Candidate(chain=chain,
                     rho=rho_named, base=base, base_transform=transform, t_s=problem.traj.t_s,
                     q=q, qd=qd, qdd=qdd,
                     objectives=Objectives(effort, size, velocity, cond, total), start=rec,
                     check=check)
