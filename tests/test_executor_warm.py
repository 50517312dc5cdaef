"""Workers started before the jobs (`ProcessExecutor.start`, `synth run`'s start-up): every
worker runs its warm-up before any job, a run whose inputs turn out bad leaves no worker
behind, and the warm-up (the job's imports and the task's catalogs) never raises."""

from __future__ import annotations

import multiprocessing
import os
from pathlib import Path

import pytest

import jobs_for_tests as jobs
from synth_cli.errors import SynthError
from synth_cli.pipeline.executor import Job, ProcessExecutor

TASK = Path(__file__).parent / "resources" / "tiny_2t1r.yaml"


def _pids_of_jobs(ex: ProcessExecutor, count: int) -> dict:
    """Start ex's 2 workers, run `count` jobs on them, close: job key -> its worker's pid."""
    ex.start(jobs=2)
    try:
        return {o.key: o.value for o in ex.run([Job(str(k), jobs.pid_of_worker, k)
                                                 for k in range(count)])}
    finally:
        ex.close()


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_started_workers_warm_up_before_their_jobs(tmp_path, method):
    out = _pids_of_jobs(ProcessExecutor(2, warm=(jobs.note_pid, (str(tmp_path),)),
                                        method=method), 6)
    warmed = {int(p.stem) for p in tmp_path.glob("*.warm")} - {os.getpid()}  # fork: here too
    # every worker that ran a job had warmed up first (a worker still warming up when the
    # other one had done all jobs is ended by close() before its warm-up finished)
    assert 1 <= len(warmed) <= 2 and set(out.values()) <= warmed
    assert not multiprocessing.active_children()       # close() reaped every worker


def test_close_ends_idle_workers_without_their_teardown(tmp_path):
    """The workers of a finished pool are idle: close() ends them (SIGTERM) and reaps them
    instead of waiting for their interpreter's teardown (here an atexit hook of 5 s; spawned
    workers: a forked one ends with os._exit, without atexit hooks)."""
    out = _pids_of_jobs(ProcessExecutor(2, warm=(jobs.slow_exit, (str(tmp_path),)),
                                        method="spawn"), 4)
    assert len(out) == 4
    assert not multiprocessing.active_children()
    assert not list(tmp_path.glob("*.exited"))         # no worker reached the end of its hook


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_started_and_closed_without_jobs_leaves_no_worker(tmp_path, method):
    ex = ProcessExecutor(2, warm=(jobs.note_pid, (str(tmp_path),)), method=method)
    ex.start(jobs=1)
    ex.close()
    assert not multiprocessing.active_children()
    warmed = {int(p.stem) for p in tmp_path.glob("*.warm")} - {os.getpid()}
    assert len(warmed) <= 1                            # one worker for one job


def test_a_bad_catalog_found_after_the_workers_started(tmp_path):
    from synth_cli.pipeline.run import RunOptions, run

    bad = tmp_path / "motors.yaml"
    bad.write_text("motors: [{name: m, rated_torque: -1 Nm}]\n")
    task = tmp_path / "task.yaml"
    task.write_text(TASK.read_text() + f"catalogs: {{motors: {bad}}}\n")
    out = tmp_path / "r.h5"
    with pytest.raises(SynthError, match="motors.yaml"):
        run(task, RunOptions(output=out, workers=2, progress=False))
    assert not multiprocessing.active_children()
    assert not out.exists() and not list(tmp_path.glob("r.h5*"))


def test_warm_up_loads_the_catalogs_and_never_raises(tmp_path):
    from synth_cli.catalog import load as catalog_load
    from synth_cli.catalog import DEFAULT_DIR
    from synth_cli.pipeline.warm import warm_up

    catalog_load._LOADED.clear()
    warm_up(TASK.read_text(), str(TASK))
    paths = {path for _, path, _ in catalog_load._LOADED}
    assert {str(DEFAULT_DIR / f"{n}.yaml") for n in ("motors", "gears", "tubes")} <= paths
    warm_up("dof: [unclosed", str(tmp_path / "task.yaml"))            # bad YAML
    warm_up(TASK.read_text().replace("2T1R", "9T9R"), str(TASK))      # bad task


def test_a_jobs_task_is_parsed_once_per_text(tmp_path):
    from synth_cli.errors import ConfigError
    from synth_cli.pipeline.warm import job_task
    from synth_cli.task import load_task

    text = TASK.read_text()
    first = job_task(text, str(TASK))
    assert job_task(text, str(TASK)) is first and first == load_task(TASK)
    edited = job_task(text.replace("seed: 3", "seed: 4"), str(TASK))
    assert edited.seed == 4 and first.seed == 3
    bad = text.replace("2T1R", "9T9R")
    for _ in range(2):                                  # errors are raised every time
        with pytest.raises(ConfigError):
            job_task(bad, str(TASK))
    bomb = text + "extra: [&a x, " + ", ".join(["*a"] * 65) + "]\n"
    with pytest.raises(ConfigError, match="refused: more than 64 YAML aliases"):
        job_task(bomb, str(TASK))                       # the bounds of `load_task`'s loader
