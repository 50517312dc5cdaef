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
import signal
import sys
import tempfile
import threading
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

from .. import interrupts
from ..errors import ConfigError

log = logging.getLogger(__name__)

MAX_ATTEMPTS = 2
START_ENV = "SYNTH_WORKER_START"  # "fork" or "spawn": how local workers start (default: auto)
START_METHODS = ("fork", "spawn")
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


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


def single_thread_env() -> None:
    """One BLAS/OpenMP thread (in a process that has not loaded its BLAS yet)."""
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")


def _threads() -> int:
    """This process's threads, C threads included (0: unknown, not Linux)."""
    try:
        return len(os.listdir("/proc/self/task"))
    except OSError:
        return 0


def start_method(requested: str | None = None, first: bool = True) -> str:
    """How a new pool's workers start: `requested`, else $SYNTH_WORKER_START, else "fork"
    for the first pool on Linux while this process has one thread (a forked worker inherits
    the imports, the parsed catalogs and a single BLAS thread, and no lock another thread
    holds), else "spawn" (a later pool replaces a broken one: by then a run has its results
    file open and the old pool's threads may still run)."""
    requested = requested or os.environ.get(START_ENV) or None
    if requested is not None:
        if requested not in START_METHODS or \
                requested not in multiprocessing.get_all_start_methods():
            raise ConfigError(f"{START_ENV}: {requested!r} is not a start method here "
                              f"(expected one of {', '.join(START_METHODS)})")
        return requested
    forkable = first and sys.platform.startswith("linux") and _threads() == 1
    return "fork" if forkable else "spawn"


def _worker_init(parent: int, warm=None, forked: bool = False) -> None:
    """In each pool worker: one BLAS thread, and end with the run even when it is SIGKILLed
    (Linux: the kernel sends SIGKILL to the worker when its parent dies); then `warm`
    ((callable, args) or None: e.g. the imports and input files of the jobs to come; it
    must not raise, a failing initializer breaks the pool). A forked worker first gets the
    default handlers of the stop signals (the parent's would raise `Stopped` here), then
    the signals that arrived since the fork (blocked in the parent around it)."""
    if forked:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        signal.signal(signal.SIGHUP, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOP_SIGNALS)
    single_thread_env()
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)
    if warm is not None:
        warm[0](*warm[1])


def _processes(pool: cf.ProcessPoolExecutor) -> list:
    """The pool's worker processes (the pool forgets them once it is shut down)."""
    return list((getattr(pool, "_processes", None) or {}).values())


def _end(procs: list, grace_s: float = 5.0) -> None:
    """SIGTERM to every live process, SIGKILL to any still alive after grace_s; all reaped."""
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(grace_s)
        if p.is_alive():
            p.kill()
            p.join(grace_s)


def stop_pool(pool: cf.ProcessPoolExecutor, grace_s: float = 5.0) -> None:
    """End a pool now: running jobs are abandoned, every worker process is ended and reaped."""
    _end(_processes(pool), grace_s)
    pool.shutdown(wait=True, cancel_futures=True)


class InlineExecutor:
    """Runs jobs one after the other in this process (`--workers 1`)."""

    def run(self, jobs: list[Job]) -> Iterator[Outcome]:
        for job in jobs:
            value = job.fn(job.arg)
            interrupts.check()  # a stop swallowed inside the job: its outcome is not kept
            yield Outcome(job.key, value)

    def close(self) -> None:
        pass


def _tracked(arg):
    """Runs a job in a worker with a marker file while it runs (to find the culprit of a crash)."""
    folder, fn, job_arg, key = arg
    marker = Path(folder) / f"{zlib.crc32(key.encode()):08x}.running"
    marker.write_text(key)
    try:
        return fn(job_arg)
    finally:
        marker.unlink(missing_ok=True)


class ProcessExecutor:
    """A process pool. When a worker dies the pool is replaced: the jobs that were running
    then (found by their marker files) are rerun one at a time in a pool of their own, so an
    innocent job that ran beside the culprit is not blamed; the others are resubmitted. A job
    whose worker dies twice fails alone.

    `start` starts the workers before `run` (they start up while the caller goes on); a pool
    whose jobs all finished is shut down without waiting for its workers to exit, `close`
    ends them.

    The first pool's workers are forked (`start_method`) when this process has a single
    thread, else spawned, as are those of a pool replacing a broken one. Before the fork
    `warm` runs here too, so the forked workers inherit its imports and files."""

    def __init__(self, workers: int, warm=None, method: str | None = None):
        if workers < 1:
            raise ConfigError(f"--workers: must be at least 1, got {workers}")
        self.workers = workers
        self.warm = warm  # (callable, args) run in every worker when it starts, or None
        self.method = method  # None: `start_method()` for each new pool
        start_method(method)  # a bad $SYNTH_WORKER_START is an error now, not at the pool
        single_thread_env()
        self._warmed = False  # `warm` ran in this process
        self._live: cf.ProcessPoolExecutor | None = None
        self._started = 0  # workers of _live started by `start` (it has run no batch yet)
        self._retired: list = []  # (manager thread, workers) of finished pools: idle workers
        self.methods: list[str] = []  # the start method of every pool so far

    def _pool(self, workers: int, launch: int) -> cf.ProcessPoolExecutor:
        """A pool of `workers`, `launch` of them started now (a forked pool starts all)."""
        method = start_method(self.method, first=not self.methods)
        forked = method == "fork"
        if forked and self.warm is not None and not self._warmed:
            self.warm[0](*self.warm[1])
            self._warmed = True
        pool = cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context(method),
                                      initializer=_worker_init,
                                      initargs=(os.getpid(), self.warm, forked))
        self.methods.append(method)
        if forked:  # a stop signal during the fork is the parent's, after it
            old = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
            try:
                pool.submit(int)  # forks every worker
            finally:
                signal.pthread_sigmask(signal.SIG_SETMASK, old)
        else:
            for _ in range(launch):
                pool.submit(int)  # a pool spawns a worker per submitted item, up to workers
        return pool

    def start(self, jobs: int | None = None) -> None:
        """Start min(workers, jobs) workers now; the first batch of `run` uses them."""
        if self._live is not None:
            return
        count = min(self.workers, self.workers if jobs is None else jobs)
        if count > 0:
            self._live, self._started = self._pool(count, count), count

    def run(self, jobs: list[Job]) -> Iterator[Outcome]:
        with tempfile.TemporaryDirectory(prefix="synth-jobs-") as folder:
            yield from self._run(jobs, Path(folder))

    def _batch(self, jobs: list[Job], workers: int, folder: Path, attempts: dict, done: dict):
        """Run jobs on one pool until all finish or the pool breaks; returns crashed keys."""
        if self._started and (self._started == workers or self._started >= len(jobs)):
            pool = self._live
        else:
            if self._live is not None:
                stop_pool(self._live)
            pool = self._live = self._pool(workers, 0)
        self._started = 0
        futures = {}
        broken = finished = False
        try:
            for job in jobs:
                attempts[job.key] += 1
                futures[pool.submit(_tracked, (str(folder), job.fn, job.arg, job.key))] = job.key
            for fut in cf.as_completed(futures):
                key = futures[fut]
                try:
                    done[key] = Outcome(key, fut.result(), attempts=attempts[key])
                except cf.process.BrokenProcessPool:
                    broken = True
                    break
                except Exception as exc:  # noqa: BLE001 - a bug in one job, not the batch
                    done[key] = Outcome(key, error=f"{type(exc).__name__}: {exc}",
                                        attempts=attempts[key])
                yield done[key]
            finished = not broken
        except BaseException:  # interrupted (or closed early): do not wait for running jobs
            stop_pool(pool)
            raise
        finally:
            if finished:  # every job done: the workers exit while the caller goes on
                self._retired.append((getattr(pool, "_executor_manager_thread", None),
                                      _processes(pool)))
                pool.shutdown(wait=False)  # (its manager thread joins the workers)
            else:
                pool.shutdown(wait=not broken, cancel_futures=True)
            self._live = None
        crashed = {p.read_text() for p in folder.glob("*.running")} if broken else set()
        for p in folder.glob("*.running"):
            p.unlink(missing_ok=True)
        for job in jobs:  # jobs that never started in a broken pool did not use an attempt
            if broken and job.key not in done and job.key not in crashed:
                attempts[job.key] -= 1
        return crashed

    def _run(self, jobs: list[Job], folder: Path) -> Iterator[Outcome]:
        attempts = {job.key: 0 for job in jobs}
        done: dict[str, Outcome] = {}
        suspects: list[Job] = []
        pending = list(jobs)
        while pending or suspects:
            for job in suspects:  # isolated: a death here is this job's own
                if attempts[job.key] >= MAX_ATTEMPTS:
                    done[job.key] = Outcome(job.key, error="worker process died twice while "
                                            "running it", attempts=attempts[job.key])
                    yield done[job.key]
                    continue
                crashed = yield from self._batch([job], 1, folder, attempts, done)
                if crashed:
                    done[job.key] = Outcome(job.key, error="worker process died twice while "
                                            "running it", attempts=attempts[job.key])
                    yield done[job.key]
            suspects = []
            if not pending:
                break
            crashed = yield from self._batch(pending, self.workers, folder, attempts, done)
            if crashed:
                log.warning("a worker process died; rerunning %d structures that were running "
                            "then, one at a time", len(crashed))
            suspects = [j for j in pending if j.key in crashed]
            pending = [j for j in pending if j.key not in done and j.key not in crashed]

    def close(self) -> None:
        """End the pool of an unfinished run (its generator may be suspended at a yield) and
        the workers of finished pools: they are idle (every job's result has arrived), so
        they get SIGTERM instead of the interpreter's teardown (0.3-0.5 s at the end of a
        run), and are reaped."""
        if self._live is not None:
            stop_pool(self._live)
            self._live = None
            self._started = 0
        while self._retired:
            thread, procs = self._retired.pop()
            _end(procs)
            if thread is not None:
                thread.join()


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
        self._pending: set = set()  # submitted, result not yet taken: cancelled on close

    def run(self, jobs: list[Job]) -> Iterator[Outcome]:
        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        by_key = {job.key: job for job in jobs}
        attempts = {job.key: 1 for job in jobs}
        futures = [self.client.submit(job.fn, job.arg, key=f"synth-{job.key}-1", pure=False)
                   for job in jobs]
        self._pending.update(futures)
        keymap = {f.key: job.key for f, job in zip(futures, jobs)}
        queue = as_completed(futures)
        for fut in queue:
            key = keymap[fut.key]
            try:
                value = fut.result()
            except Exception as exc:  # noqa: BLE001
                if not isinstance(exc, KilledWorker):
                    self._done(fut)
                    yield Outcome(key, error=f"{type(exc).__name__}: {exc}",
                                  attempts=attempts[key])
                    continue
                if attempts[key] < MAX_ATTEMPTS:
                    attempts[key] += 1
                    job = by_key[key]
                    new = self.client.submit(job.fn, job.arg, key=f"synth-{key}-{attempts[key]}",
                                             pure=False)
                    self._pending.add(new)
                    keymap[new.key] = key
                    queue.add(new)
                else:
                    yield Outcome(key, error="Dask worker died twice while running it",
                                  attempts=attempts[key])
                self._done(fut)
                continue
            self._done(fut)
            yield Outcome(key, value, attempts=attempts[key])

    def _done(self, fut) -> None:
        self._pending.discard(fut)
        fut.release()

    def close(self) -> None:
        """Cancel this run's unfinished structures on the cluster, then disconnect."""
        if self.client is None:
            return
        if self._pending:
            try:
                self.client.cancel(list(self._pending), force=True)
            except Exception as exc:  # noqa: BLE001 - the cluster may be gone already
                log.warning("could not cancel the unfinished structures on the cluster: %s",
                            exc)
        self._pending.clear()
        self.client.close()
        self.client = None


def local_workers(workers: int | None, scheduler: str | None) -> int:
    """The local worker processes of a run: 0 on a Dask cluster, 1 in this process."""
    if scheduler:
        return 0
    if workers is None:
        workers = os.cpu_count() or 1
    if workers < 1:
        raise ConfigError(f"--workers: must be at least 1, got {workers}")
    return workers


def make_executor(workers: int | None, scheduler: str | None, warm=None):
    """warm: (callable, args) run once in every local worker process when it starts."""
    local = local_workers(workers, scheduler)
    if not local:
        return DaskExecutor(scheduler)
    return InlineExecutor() if local == 1 else ProcessExecutor(local, warm)
