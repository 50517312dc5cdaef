"""Seeded starts for loop 2, screened before IPOPT sees them.

A start is a random rho (uniform in its bounds) and a random q at the first keypoint, carried
along the keypoints by Newton continuation (second-order prediction from the previous one),
with qd, qdd from the Jacobian. Batched over many samples at once. A start is screened when it
reaches every keypoint, keeps one sign of det J and fits each joint's travel range; screened
starts are ranked by how far they miss the conditioning and step bounds. A start whose bodies
come closer than the safety distance at a keypoint (self-collision, obstacles, floor,
installation space; exact distances from `synth_cli.bodies`) is not screened. For 2T1R the
sampled rho is projected onto the tool-height row (kinematics/plane.py), so every start has
its tool point on the task plane.
Samples whose inverse kinematics fails at the first keypoint, or whose bodies collide there
(most rejected samples: docs/performance.md "Issue 12: the on/off ratio again"), are not
carried along the other keypoints, nor are samples that fail a later keypoint (its inverse
kinematics, a sign change of det J, or more travel than the joint's range so far: they can no
longer be screened, and a sample that keeps failing kept every later keypoint's Newton steps
at their maximum; docs/performance.md "Issue 15: loop 2's CPU outside IPOPT, bit for bit")
(PRUNE; not with fallback starts, which rank unscreened samples); the screened starts are the
same bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..bodies import frames_at
from .ik import BatchKinematics, newton, rates
from .nlp import BRANCH_STEP, Loop2Problem

ROUNDS = 3
# samples that cannot be screened (the first keypoint's inverse kinematics or a collision
# there, a later keypoint's inverse kinematics, det J's sign, the travel) are not carried
# along the later keypoints (`_batch`); the screened starts are the same bit for bit
PRUNE = True
DOOM_MARGIN = 1e-9  # rad or m: a pruned sample's travel exceeds its range by more (`_batch`)


@dataclass(frozen=True, eq=False)
class Start:
    rho: np.ndarray
    centre: np.ndarray  # (n,) joint window centres
    q: np.ndarray  # (M, n)
    qd: np.ndarray
    qdd: np.ndarray
    sign: int
    screened: bool
    violation: float  # soft violation when screened, hard violation otherwise


def _sample(problem: Loop2Problem, rng: np.random.Generator, count: int):
    lo, hi = problem.rho_lo.copy(), problem.rho_hi.copy()
    if "base_yaw" in problem.chain.params:
        k = problem.chain.params.index("base_yaw")
        lo[k], hi[k] = -math.pi, math.pi
    rho = lo + (hi - lo) * rng.random((count, len(lo)))
    if problem.plane is not None:  # 2T1R: the tool point on the task plane
        rho = problem.plane.project(rho, lo, hi)
    q = problem.q_lo + (problem.q_hi - problem.q_lo) * rng.random((count, problem.n))
    return rho, q


def _wrap(problem: Loop2Problem, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shift revolute joints by multiples of 2 pi (the same for all keypoints of a start) to
    a mid-range in [-pi, pi]; -> q and the window centres (mid-range of each joint)."""
    mid = (q.max(axis=1) + q.min(axis=1)) / 2  # (P, n)
    shift = np.round(mid / (2 * math.pi)) * 2 * math.pi
    shift[:, ~problem.revolute] = 0.0
    return q - shift[:, None, :], mid - shift


def _batch(problem: Loop2Problem, kin: BatchKinematics, rho: np.ndarray, q: np.ndarray,
           prune: bool = False):
    """The sampled starts (rho, q at the first keypoint; `_sample`) carried along the
    keypoints. `prune`: samples that cannot be screened are not carried on: after the first
    keypoint those whose inverse kinematics failed or whose bodies collide there, after any
    later one those whose inverse kinematics failed there, whose det J changed sign, or whose
    joints' travel so far exceeds their range (by more than DOOM_MARGIN: the travel of the
    wrapped q differs from this one's by rounding only): each makes `_violation`'s hard
    violation positive whatever follows. They come back with an infinite IK
    error at the keypoints after (so not screened, and no fallback). The others get bit for
    bit what they get unpruned, and what they get in a batch of other samples: every
    sample's Newton steps, rates and clearances are its own."""
    kp, m, n = problem.kp, problem.m, problem.n
    count = rho.shape[0]
    qs, qds, qdds, errs, dets, mus = [], [], [], [], [], []
    qd = qdd = None
    keep = np.arange(count)
    full = None  # pruned: (q, qd, qdd, err, det, mu) of every sample at every keypoint
    for k in range(m):
        size = keep.size
        pd = np.tile(kp.position_m[k], (size, 1))
        rd = np.tile(kp.rotation[k], (size, 1, 1))
        if k:
            dt = kp.t_s[k] - kp.t_s[k - 1]
            q = q + qd * dt + 0.5 * qdd * dt**2
        q, err, jac = newton(problem, kin, q, rho[keep], pd, rd, 40 if k == 0 else 8,
                             tol=1e-12, jacobian=True)
        with np.errstate(all="ignore"):
            qd, qdd, js = rates(problem, kin, q, rho[keep], np.tile(kp.twist[k], (size, 1)),
                                np.tile(kp.twist_rate[k], (size, 1)), jac)
            det = np.linalg.det(js)
            mu = np.abs(det) / np.maximum((js**2).sum(axis=(1, 2)) / n, 1e-300) ** (n / 2)
        if not (np.isfinite(qd).all() and np.isfinite(qdd).all()):  # the rows' checks
            bad = ~np.isfinite(qd).all(axis=1) | ~np.isfinite(qdd).all(axis=1)
            qd, qdd = np.where(bad[:, None], 0.0, qd), np.where(bad[:, None], 0.0, qdd)
            err = np.where(bad, np.inf, err)
        if not prune:
            qs.append(q)
            qds.append(qd)
            qdds.append(qdd)
            errs.append(err)
            dets.append(det)
            mus.append(mu)
            continue
        if k == 0:
            alive = err <= 1e-8
            if alive.any() and problem.rowfns.checks_clearance:
                alive[alive] = _collision(problem, rho[alive], q[alive][:, None]) == 0
            # every keypoint of every sample: the first one's values, an infinite error
            full = [np.repeat(v[:, None], m, axis=1) for v in (q, qd, qdd, err, det, mu)]
            full[3][:, 1:] = np.inf
            sign0, lo, hi = np.sign(det), q.copy(), q.copy()
        else:
            for out, v in zip(full, (q, qd, qdd, err, det, mu)):
                out[keep, k] = v
            lo[keep], hi[keep] = np.minimum(lo[keep], q), np.maximum(hi[keep], q)
            travel = ((hi[keep] - lo[keep]) / 2 > problem.half_range + DOOM_MARGIN).any(axis=1)
            alive = ~((err > 1e-8) | (np.sign(det) != sign0[keep]) | travel)
        if not alive.all():
            keep = keep[alive]
            q, qd, qdd = q[alive], qd[alive], qdd[alive]
        if not keep.size:
            break
    if prune:
        q_all, centre = _wrap(problem, full[0])
        return rho, centre, q_all, full[1], full[2], full[3], full[4], full[5]
    q_all, centre = _wrap(problem, np.stack(qs, axis=1))
    qd_all, qdd_all = np.stack(qds, axis=1), np.stack(qdds, axis=1)
    err, det, mu = np.stack(errs, 1), np.stack(dets, 1), np.stack(mus, 1)
    return rho, centre, q_all, qd_all, qdd_all, err, det, mu


def _violation(problem: Loop2Problem, q, qd, qdd, err, det, mu):
    """Per start: (hard, soft) violations. Hard: inverse kinematics at every keypoint, one
    sign of det J, each joint's travel inside its range (0 = screened). Soft, for ranking the
    screened starts: the conditioning bound and the step bound, which IPOPT can repair."""
    span = (q.max(axis=1) - q.min(axis=1)) / 2
    lim = np.maximum(span - problem.half_range, 0)
    sign = np.sign(det[:, :1])
    cond = np.maximum(problem.mu_min - np.where(np.sign(det) == sign, mu, -mu), 0)
    dt = np.diff(problem.kp.t_s)[None, :, None]
    step = (q[:, 1:] - q[:, :-1] - dt / 2 * (qd[:, 1:] + qd[:, :-1])
            - dt**2 / 12 * (qdd[:, :-1] - qdd[:, 1:]))
    step_v = np.maximum(np.abs(step) - BRANCH_STEP, 0)
    ik = np.where(err > 1e-8, np.minimum(err, 1e6), 0.0)
    flips = (np.sign(det) != sign).sum(axis=1)
    with np.errstate(invalid="ignore"):
        hard = lim.sum(axis=1) + 10 * ik.sum(axis=1) + flips
        soft = cond.sum(axis=1) / max(problem.mu_min, 1e-12) + step_v.sum(axis=(1, 2))
    hard = np.where(np.isfinite(hard), hard, np.inf)
    return hard, np.where(np.isfinite(soft), soft, np.inf), sign[:, 0]


def _collision(problem: Loop2Problem, rho, q) -> np.ndarray:
    """Per start: the sum over keypoints and checked pairs of how far the clearance falls
    short of the safety distance (0: collision-free at every keypoint)."""
    if not problem.rowfns.checks_clearance:
        return np.zeros(q.shape[0])
    count, m, n = q.shape
    frames, t_ee = frames_at(problem.model, q.reshape(-1, n), np.repeat(rho, m, axis=0))
    a, b = problem.bodies.endpoints(frames, t_ee)
    safety = problem.environment.safety_distance_m
    values = problem.bodies.clearances(a, b, problem.environment, below=safety).values
    short = np.maximum(safety - values, 0.0)
    with np.errstate(invalid="ignore"):
        out = short.reshape(count, m, -1).sum(axis=(1, 2))
    return np.where(np.isfinite(out), out, np.inf)


def _ahead(problem: Loop2Problem, prune: bool, rounds: int, good: int, need: int) -> int:
    """How many sampling rounds to draw together after `rounds` with `good` screened starts
    of the `need`: one where nothing is checked (or unpruned: the old path), else as many as
    the yield so far says are needed (all that are left when nothing passed). A round costs
    mostly per keypoint, not per sample, so rounds drawn together cost little more than one
    (scara_cell: 64 samples 25 ms, 192 samples 33 ms CPU)."""
    left = ROUNDS - rounds
    if not (prune and problem.rowfns.checks_clearance) or not rounds:
        return 1
    if not good:
        return left
    return max(1, min(left, math.ceil((need - good) * rounds / good)))


def generate_starts(problem: Loop2Problem, kin: BatchKinematics, rng: np.random.Generator,
                    count: int, fallback: int = 0) -> tuple[list[Start], int]:
    """Up to `count` screened starts and the number of samples drawn. Sampling goes on in
    rounds until 2 x count starts pass (or ROUNDS are done); the `count` with the smallest soft
    violation are used. When none passes, the `fallback` least-violating, unscreened.
    Where bodies are checked, several rounds may be drawn and carried along together
    (`_ahead`); the rounds that turn out not to be needed are dropped and the generator is set
    back to where it was after the last round used, so the starts, the samples drawn and the
    generator's state are those of one round at a time, bit for bit."""
    batch = max(32, 8 * count)
    prune = PRUNE and not fallback  # the fallback ranks unscreened starts by their violation
    good: list[Start] = []
    spare: list[Start] = []
    rounds = 0
    while rounds < ROUNDS:
        ahead = _ahead(problem, prune, rounds, len(good), 2 * count)
        samples, states = [], []
        for _ in range(ahead):  # each round's draws as if drawn alone (2T1R: projected)
            samples.append(_sample(problem, rng, batch))
            states.append(rng.bit_generator.state)
        rho, centre, q, qd, qdd, err, det, mu = _batch(
            problem, kin, np.concatenate([r for r, _ in samples]),
            np.concatenate([v for _, v in samples]), prune)
        size = rho.shape[0]
        hard, soft, sign = _violation(problem, q, qd, qdd, err, det, mu)
        if prune:  # only whether a start collides matters: its sum only for the fallback
            ok = hard == 0
            collision = np.zeros(size)
            if ok.any():
                collision[ok] = _collision(problem, rho[ok], q[ok])
        else:
            collision = _collision(problem, rho, q)
        hard = hard + 10 * collision
        if problem.plane is not None:  # the plane out of reach inside the bounds
            off = problem.plane.violation(rho)
            hard = hard + np.where(off > 1e-9, off, 0.0)
        enough = False
        for j in range(ahead):
            rounds += 1
            for i in range(j * batch, (j + 1) * batch):
                screened = bool(hard[i] == 0)
                start = Start(rho[i], centre[i], q[i], qd[i], qdd[i], int(sign[i]) or 1,
                              screened, float(soft[i] if screened else hard[i]))
                (good if screened else spare).append(start)
            if len(good) >= 2 * count:
                enough = True
                if j < ahead - 1:  # the later rounds were not needed: as if never drawn
                    rng.bit_generator.state = states[j]
                break
        if enough:
            break
    drawn = rounds * batch
    if good:
        good.sort(key=lambda s: s.violation)  # stable: ties keep the sampling order
        return good[:count], drawn
    spare = [s for s in spare if np.isfinite(s.violation)]
    spare.sort(key=lambda s: s.violation)
    return spare[:fallback], drawn


def warm_starts(problem: Loop2Problem, candidates) -> list[Start]:
    """Starts at earlier candidates' solutions (round 2 and 3 of the pipeline): rho, and at the
    keypoints q, qd, qdd of the candidate's trajectory in the problem's joint coordinates (the
    candidate's chain holds the window shift c - mid in its joint offsets, q = q_cand + shift),
    the window centres c and the determinant sign. The lifted torques follow from the current
    link model in `Loop2Problem.pack`."""
    mid = (problem.q_lo + problem.q_hi) / 2
    idx = problem.kp.index
    out = []
    for cand in candidates:
        if cand.chain.params != problem.chain.params or cand.q.shape[1] != problem.n:
            raise ValueError(f"warm start from {cand.chain.name} does not fit "
                             f"{problem.chain.name}")
        numeric = np.array([isinstance(j.offset, float) for j in problem.chain.joints])
        shift = np.array([c.offset - p.offset if ok else 0.0 for c, p, ok in
                          zip(cand.chain.joints, problem.chain.joints, numeric)])
        q = cand.q[idx] + shift
        # a joint whose offset is a free parameter keeps its coordinates (no shift was made)
        centre = np.where(numeric, shift + mid, (q.max(axis=0) + q.min(axis=0)) / 2)
        out.append(Start(cand.rho_vector.copy(), centre, q, cand.qd[idx].copy(),
                         cand.qdd[idx].copy(), int(cand.start.det_sign), True, 0.0))
    return out
