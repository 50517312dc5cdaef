"""Running one job per structure: in-process, on local worker processes, or on a Dask cluster.

Jobs are (key, picklable callable, argument); results come back keyed, in completion order.
A job whose worker dies is retried once; a second death is reported as a failure of that job
only. Each job seeds its own generator from (seed, structure name), so results do not depend
on the executor or the number of workers.
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import multiprocessing
import os
import threading
from dataclasses import dataclass
from typing import Any, Callable, Iterator

from ..errors import ConfigError

log = logging.getLogger(__name__)

MAX_ATTEMPTS = 2


@dataclass(frozen=True)
class Job:
    key: str
    fn: Callable[[Any], Any]
    arg: Any


@dataclass(frozen=True)
class Outcome:
    key: str
    value: Any = None
    error: str = ""          # non-empty: the job could not be completed (worker died twice)
    attempts: int = 1


def _single_thread_env() -> None:
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


class InlineExecutor:
    """Runs jobs one after the other in this process (`--workers 1`)."""

    def run(self, jobs: list[Job]) -> Iterator[Outcome]:
        for job in jobs:
            yield Outcome(job.key, job.fn(job.arg))

    def close(self) -> None:
        pass


class ProcessExecutor:
    """A process pool; a broken pool (a dead worker) is replaced, unfinished jobs resubmitted."""

    def __init__(self, workers: int):
        if workers < 1:
            raise ConfigError(f"--workers: must be at least 1, got {workers}")
        self.workers = workers
        _single_thread_env()
        self._ctx = multiprocessing.get_context("spawn")

    def _pool(self):
        return cf.ProcessPoolExecutor(self.workers, mp_context=self._ctx,
                                      initializer=_single_thread_env)

    def run(self, jobs: list[Job]) -> Iterator[Outcome]:
        pending = {job.key: job for job in jobs}
        attempts = {job.key: 0 for job in jobs}
        while pending:
            pool = self._pool()
            futures = {}
            for key, job in pending.items():
                attempts[key] += 1
                futures[pool.submit(job.fn, job.arg)] = key
            broken = False
            try:
                for fut in cf.as_completed(futures):
                    key = futures[fut]
                    try:
                        value = fut.result()
                    except cf.process.BrokenProcessPool:
                        broken = True
                        break
                    except Exception as exc:  # noqa: BLE001 - a bug in one job, not the batch
                        del pending[key]
                        yield Outcome(key, error=f"{type(exc).__name__}: {exc}",
                                      attempts=attempts[key])
                        continue
                    del pending[key]
                    yield Outcome(key, value, attempts=attempts[key])
            finally:
                pool.shutdown(wait=not broken, cancel_futures=True)
            if broken:
                for key in [k for k in pending if attempts[k] >= MAX_ATTEMPTS]:
                    del pending[key]
                    yield Outcome(key, error="worker process died twice while running it",
                                  attempts=attempts[key])
                if pending:
                    log.warning("a worker process died; restarting the pool for %d unfinished "
                                "structures", len(pending))

    def close(self) -> None:
        pass


def connect_dask(address: str, timeout_s: float = 10.0):
    """A distributed.Client for `address`, or ConfigError within about `timeout_s` seconds.

    The client is created in a daemon thread: a port where something that is not a Dask
    scheduler listens would otherwise hang the handshake forever.
    """
    if not address.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        raise ConfigError(f"--scheduler: {address!r} is not a scheduler address "
                          f"(expected tcp://HOST:PORT)")
    try:
        import distributed
    except ImportError:
        raise ConfigError("--scheduler needs dask.distributed (pip install distributed)") from None
    box: dict[str, Any] = {}

    def target():
        try:
            box["client"] = distributed.Client(address, timeout=f"{timeout_s}s")
        except Exception as exc:  # noqa: BLE001 - reported below as one line
            box["error"] = exc

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(timeout_s + 2.0)
    if "client" in box:
        return box["client"]
    reason = box.get("error") or f"no answer within {timeout_s:.0f} s"
    raise ConfigError(f"--scheduler: cannot connect to {address}: {reason}")


class DaskExecutor:
    def __init__(self, address: str, timeout_s: float = 10.0):
        self.client = connect_dask(address, timeout_s)

    def run(self, jobs: list[Job]) -> Iterator[Outcome]:
        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        by_key = {job.key: job for job in jobs}
        attempts = {job.key: 1 for job in jobs}
        futures = [self.client.submit(job.fn, job.arg, key=f"synth-{job.key}-1", pure=False)
                   for job in jobs]
        keymap = {f.key: job.key for f, job in zip(futures, jobs)}
        queue = as_completed(futures)
        for fut in queue:
            key = keymap[fut.key]
            try:
                value = fut.result()
            except Exception as exc:  # noqa: BLE001
                if not isinstance(exc, KilledWorker):
                    fut.release()
                    yield Outcome(key, error=f"{type(exc).__name__}: {exc}",
                                  attempts=attempts[key])
                    continue
                if attempts[key] < MAX_ATTEMPTS:
                    attempts[key] += 1
                    job = by_key[key]
                    new = self.client.submit(job.fn, job.arg, key=f"synth-{key}-{attempts[key]}",
                                             pure=False)
                    keymap[new.key] = key
                    queue.add(new)
                else:
                    yield Outcome(key, error="Dask worker died twice while running it",
                                  attempts=attempts[key])
                fut.release()
                continue
            fut.release()
            yield Outcome(key, value, attempts=attempts[key])

    def close(self) -> None:
        self.client.close()


def make_executor(workers: int | None, scheduler: str | None):
    if scheduler:
        return DaskExecutor(scheduler)
    if workers is None:
        workers = os.cpu_count() or 1
    if workers < 1:
        raise ConfigError(f"--workers: must be at least 1, got {workers}")
    return InlineExecutor() if workers == 1 else ProcessExecutor(workers)
