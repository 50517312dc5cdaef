"""The in-process cache of loop-2 problems: the NLP (SX graph, nlpsol, bounds) and the batched
kinematics of one (structure, task, trajectory) are built once and reused by every round.

The key is the structure's name and a SHA-256 of everything the problem depends on: the
structure record, the task's content except what loop 2 never reads (name, source, seed,
catalogs, drive-train settings), and the trajectory samples (times, poses, twists). The
nominal link model is not in the key: it is an NLP parameter. Bounded LRU (MAX_PROBLEMS).
"""

from __future__ import annotations

import collections
import dataclasses
import hashlib
import threading
import time

import numpy as np

from ..structures import Structure
from ..task.schema import Task
from ..task.trajectory import Trajectory
from .ik import BatchKinematics
from .nlp import Loop2Problem

MAX_PROBLEMS = 2  # a worker runs one structure at a time; a 6-joint NLP holds ~17 MB

_cache: collections.OrderedDict[tuple[str, str], tuple[Loop2Problem, BatchKinematics]] = \
    collections.OrderedDict()
# per problem_key(bodies=False): the last problem of it, whose bodies-free parts a new problem
# of the same key adopts (the pipeline's rounds 2 and 3: other body sizes)
_donors: collections.OrderedDict[tuple[str, str], tuple[Loop2Problem, BatchKinematics]] = \
    collections.OrderedDict()
_lock = threading.Lock()
_build_lock = threading.Lock()  # a cached problem may reach two threads before its NLP exists


def problem_key(structure: Structure, task: Task, traj: Trajectory, *,
                bodies: bool = True) -> tuple[str, str]:
    """(structure name, SHA-256 of what loop 2 reads); bodies=False: without the bodies and
    the environment (the key of what `Loop2Problem.adopt` shares)."""
    loop2_task = dataclasses.replace(task, name="", source=None, seed=0,
                                     catalogs=type(task.catalogs)(),
                                     drivetrain=type(task.drivetrain)())
    if not bodies:
        loop2_task = dataclasses.replace(loop2_task, bodies=type(task.bodies)(),
                                         environment=type(task.environment)())
    h = hashlib.sha256(repr(structure).encode())
    h.update(repr(loop2_task).encode())
    for a in (traj.t_s, traj.position_m, traj.rotation, traj.twist, traj.twist_rate):
        a = np.ascontiguousarray(a, dtype=float)
        h.update(repr(a.shape).encode())
        h.update(a.tobytes())
    return structure.name, h.hexdigest()


def cached_problem(structure: Structure, task: Task, traj: Trajectory
                   ) -> tuple[Loop2Problem, BatchKinematics, float]:
    """(problem with its NLP built, its batched kinematics, build time in s: 0 on a hit)."""
    key = problem_key(structure, task, traj)
    with _lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return hit[0], hit[1], 0.0
    t0 = time.perf_counter()
    problem = Loop2Problem(structure, task, traj)
    free_key = problem_key(structure, task, traj, bodies=False)
    with _lock:
        donor = _donors.get(free_key)
    # the NLPs are built when a start needs them (`build_nlp`): a structure without a
    # screened start never builds (nor compiles) one
    if donor is not None:
        problem.adopt(donor[0])
        kin = donor[1]  # the chain's kinematics only
    else:
        kin = BatchKinematics(problem)
    build_s = time.perf_counter() - t0
    with _lock:
        _cache[key] = (problem, kin)
        _cache.move_to_end(key)
        while len(_cache) > MAX_PROBLEMS:
            _cache.popitem(last=False)
        _donors[free_key] = (problem, kin)
        _donors.move_to_end(free_key)
        while len(_donors) > MAX_PROBLEMS:
            _donors.popitem(last=False)
    return problem, kin, build_s


def build_nlp(problem: Loop2Problem) -> float:
    """Build the problem's first NLP (`nlp_free`: the SX graph, its compiled keypoint functions
    where `SYNTH_LOOP2_CODEGEN` says so, the solver) unless it is built; -> seconds spent (the
    NLP with every clearance row follows when a start needs it: kinematics/activeset.py)."""
    if "nlp_free" in problem.__dict__:
        return 0.0
    t0 = time.perf_counter()
    with _build_lock:
        problem.nlp_free  # noqa: B018
    return time.perf_counter() - t0


def clear() -> None:
    with _lock:
        _cache.clear()
        _donors.clear()
