"""`synth run`: every structure of the task through loops 2 and 3, results written as they come.

This module only orchestrates: it validates everything before any output is touched, hands
one job per structure to an executor, and gives each finished structure to the results writer.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import signal
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable


from ..errors import ConfigError, SynthError, WriteError
from ..results import ResultsWriter, Status, StructureResult
from ..results.lock import OutputLock
from ..results.writer import RunHeader, check_output_folder
from .executor import Job, make_executor
from .job import task_catalogs
from .warm import warm_up
from .signals import hold_for_tests, signal_name, signal_number

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RunOptions:
    output: Path
    workers: int | None = None
    scheduler: str | None = None
    seed: int | None = None
    resume: bool = False
    overwrite: bool = False
    structures: tuple[str, ...] | None = None
    cache: Path | None = None
    progress: bool = True


@dataclass(frozen=True)
class JobSpec:
    """What a worker needs for one structure: small, picklable, no arrays."""

    task_text: str
    task_path: str
    structure: str
    seed: int
    cache: str | None
    status_dir: str | None = None  # where a job notes its current stage (progress display)


@dataclass
class RunSummary:
    output: Path
    ranking: list[StructureResult]
    computed: int
    skipped: int
    wall_s: float

    def counts(self) -> dict[str, int]:
        out = {s.value: 0 for s in Status}
        for r in self.ranking:
            out[r.status.value] += 1
        return out


class Interrupted(Exception):
    """Ctrl-C, SIGTERM or SIGHUP during a run; the results so far are on disk."""

    def __init__(self, output: Path, done: int, total: int, signum: int = signal.SIGINT):
        why = "" if signum == signal.SIGINT else f" by {signal_name(signum)}"
        super().__init__(f"interrupted{why} after {done} of {total} structures; results so far "
                         f"are in {output}. Resume with the same command and --resume")
        self.output = output
        self.signum = int(signum)


class WriteFailed(SynthError):
    """The results could not be written (a full disk); the finished shards are kept."""

    def __init__(self, reason: WriteError, output: Path, parts: Path, kept: int):
        super().__init__(f"{reason}; the finished structures ({kept}) are kept in {parts}. "
                         f"Free some space, then resume with the same command and --resume")
        self.output = output


def _file_sha(path) -> str | None:
    if path is None:
        return None
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def normalized_task_text(task) -> str:
    """The task as canonical JSON, catalog and CSV contents identified by their sha256."""
    data = dataclasses.asdict(task)
    data.pop("source", None)
    data["bodies"].pop("sizes_m", None)  # not a task key (the pipeline's rounds set it)
    data["catalog_sha256"] = {k: _file_sha(v) for k, v in dataclasses.asdict(task.catalogs).items()}
    path = getattr(task.trajectory, "path", None)
    if path is not None:
        data["trajectory_csv_sha256"] = _file_sha(path)
    return json.dumps(data, sort_keys=True, indent=1, default=lambda o: getattr(o, "value", str(o)))


def environment_json(task) -> str:
    """The root attribute `environment`: the task's environment and bodies sections."""
    bodies = dataclasses.asdict(task.bodies)
    bodies.pop("sizes_m", None)  # not a task key (the pipeline's rounds set it)
    return json.dumps({"environment": dataclasses.asdict(task.environment),
                       "bodies": bodies}, sort_keys=True,
                      default=lambda o: getattr(o, "value", str(o)))


def trajectory_arrays(traj) -> dict:
    """The names of `trajectory/` in the results file."""
    return {"t": traj.t_s, "position": traj.position_m, "rotation": traj.rotation,
            "velocity": traj.velocity_m_s, "angular_velocity": traj.angular_velocity_rad_s,
            "acceleration": traj.acceleration_m_s2,
            "angular_acceleration": traj.angular_acceleration_rad_s2}


def select_structures(task, names: tuple[str, ...] | None):
    from ..structures import enumerate_structures, get_structure

    if not names:
        return enumerate_structures(task.dof)
    picked = []
    for name in names:
        s = get_structure(name)
        if s.dof is not task.dof:
            raise ConfigError(f"--structures: {name} is a {s.dof.value} structure, the task "
                              f"needs {task.dof.value}")
        picked.append(s)
    return tuple(picked)


def default_job() -> Callable[[JobSpec], StructureResult]:
    from .job import run_structure

    return run_structure


class _StageWatcher:
    """Shows the stage of every running structure in the progress bar's postfix."""

    def __init__(self, bar, folder: Path, interval_s: float = 0.5):
        import threading

        self.bar, self.folder = bar, folder
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, args=(interval_s,), daemon=True)
        self._thread.start()

    def _loop(self, interval_s: float) -> None:
        while not self._stop.wait(interval_s):
            try:
                running = sorted((p.name, p.read_text()) for p in self.folder.iterdir())
            except OSError:
                continue
            self.bar.set_postfix_str(", ".join(f"{n}: {s}" for n, s in running), refresh=True)

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(2.0)


def run(task_path, options: RunOptions, job: Callable[[JobSpec], StructureResult] | None = None,
        progress_factory=None) -> RunSummary:
    from ..task import build_trajectory, load_task
    from ..task.memory import check_memory, parallel_jobs

    start = time.monotonic()
    task_path = Path(task_path)
    task = load_task(task_path)
    structures = select_structures(task, options.structures)
    raw_text = task_path.read_text()
    executor = None
    if not options.scheduler:  # local workers start up while the inputs are checked
        executor = make_executor(options.workers, None,
                                 warm=(warm_up, (raw_text, str(task_path.resolve()))))
        if hasattr(executor, "start"):
            executor.start(len(structures))
    try:
        task_catalogs(task)  # every input is checked before any output is touched
        seed = task.seed if options.seed is None else options.seed
        names = tuple(s.name for s in structures)
        check_memory(task, max(len(s.joints) for s in structures), len(structures),
                     parallel_jobs(options.workers, options.scheduler, len(structures)))
        traj = build_trajectory(task)
        text = normalized_task_text(task)
        header = RunHeader(seed=seed, task_text=text,
                           task_sha256=hashlib.sha256(text.encode()).hexdigest(),
                           trajectory=trajectory_arrays(traj), gravity=task.gravity_m_s2,
                           structures=names, environment=environment_json(task))
        check_output_folder(options.output)
        with OutputLock(options.output):  # one writer per results file, before any output
            return _run_locked(options, header, names, task_path, raw_text, seed, job,
                               progress_factory, start, executor)
    except BaseException:
        if executor is not None:
            executor.close()
        raise


def _run_locked(options: RunOptions, header: RunHeader, names, task_path: Path, raw_text: str,
                seed: int, job, progress_factory, start: float, executor=None) -> RunSummary:
    if executor is None:
        executor = make_executor(options.workers, options.scheduler)
    try:
        writer = ResultsWriter(options.output, header, resume=options.resume,
                               overwrite=options.overwrite)
    except BaseException:
        executor.close()
        raise
    done = writer.done()
    todo = [n for n in names if n not in done]
    job = job or default_job()
    bar = progress_factory(total=len(names), initial=len(names) - len(todo)) \
        if progress_factory else None
    status_dir = None
    if bar is not None:
        try:  # the stages in the progress bar are a convenience (a full disk: none)
            (writer.parts / ".status").mkdir(exist_ok=True)
            status_dir = writer.parts / ".status"
        except OSError:
            pass
    jobs = [Job(n, job, JobSpec(task_text=raw_text, task_path=str(task_path.resolve()),
                                structure=n, seed=seed,
                                cache=str(options.cache) if options.cache else None,
                                status_dir=str(status_dir) if status_dir else None))
            for n in todo]
    watcher = _StageWatcher(bar, status_dir) if status_dir is not None else None
    computed = 0
    try:
        for outcome in executor.run(jobs):
            result = outcome.value if not outcome.error else StructureResult(
                name=outcome.key, status=Status.FAILED, message=outcome.error)
            result.attempts = outcome.attempts
            writer.add(result)
            computed += 1
            if bar is not None:
                bar.update(1)
            if computed == 1:
                hold_for_tests()
        writer.finalize()
    except WriteError as exc:  # a full disk: stop, keep the shards, no temporary file
        executor.close()
        raise WriteFailed(exc, options.output, writer.parts, len(writer.shards())) from None
    except KeyboardInterrupt as exc:  # also SIGTERM, SIGHUP and while the final file is written
        executor.close()  # no worker outlives the run, whatever it was doing
        try:
            writer.rebuild(complete=False)
        except WriteError as write_exc:
            log.warning("%s; the finished structures are kept in %s", write_exc, writer.parts)
        raise Interrupted(options.output, len(writer.done()), len(names),
                          signal_number(exc)) from None
    finally:
        if watcher is not None:
            watcher.stop()
        if bar is not None:
            bar.close()
        executor.close()
    return RunSummary(output=options.output, ranking=writer.ranking(), computed=computed,
                      skipped=len(names) - len(todo), wall_s=time.monotonic() - start)
