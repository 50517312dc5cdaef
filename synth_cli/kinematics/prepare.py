"""Fill the compiled-code cache with loop 2's keypoint functions of every structure of a task
ahead of a run (`synth prepare TASK`). The functions depend on the chain only (structure, base
placement pattern, tool offset), so this serves every task with the same chains."""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing import get_context

from ..structures import Structure
from ..task.schema import Task
from ..task.trajectory import build_trajectory
from .kernels import compile_kernels
from .nlp import Loop2Problem


@dataclass(frozen=True)
class Prepared:
    name: str
    compile_cpu_s: float  # 0 when everything was in the cache already
    wall_s: float


def prepare_one(structure: Structure, task: Task) -> Prepared:
    t0 = time.perf_counter()
    problem = Loop2Problem(structure, task, build_trajectory(task))
    spent = compile_kernels(problem.chain_key, problem._local)
    return Prepared(structure.name, spent, time.perf_counter() - t0)


def prepare(structures, task: Task, workers: int = 1, report=lambda p: None
            ) -> list[Prepared]:
    """Compile the keypoint functions of `structures` (in `workers` processes)."""
    if workers <= 1:
        out = []
        for s in structures:
            out.append(prepare_one(s, task))
            report(out[-1])
        return out
    out = []
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn")) as pool:
        futures = [pool.submit(prepare_one, s, task) for s in structures]
        for fut in as_completed(futures):
            out.append(fut.result())
            report(out[-1])
    return out
