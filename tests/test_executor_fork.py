"""Forked workers (`ProcessExecutor` on Linux while the process has one thread): they inherit
the warm-up done once in the parent (its imports are not repeated), they have the default
stop-signal handlers (not the parent's `Stopped`), crashes are recovered as with spawned
workers, and the start method falls back to spawn where forking is unsafe."""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

import jobs_for_tests as jobs
from synth_cli.errors import ConfigError
from synth_cli.pipeline.executor import START_ENV, Job, ProcessExecutor, start_method
from synth_cli.pipeline.signals import stop_on_signals

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux: fork")
STOPS = {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}


def _states(method: str, tmp_path: Path, monkeypatch, count: int = 4):
    """Run `count` worker_state jobs on a started 2-worker pool inside stop_on_signals."""
    probe = tmp_path / "probe"
    probe.mkdir()
    monkeypatch.setenv("SYNTH_TEST_PROBE", str(probe))
    sys.modules.pop("import_probe", None)
    jobs.WARMED.clear()
    ex = ProcessExecutor(2, warm=(jobs.warm_note, (str(tmp_path),)), method=method)
    with stop_on_signals():
        ex.start(jobs=2)
        try:
            out = {o.key: o.value for o in ex.run([Job(str(k), jobs.worker_state, k)
                                                     for k in range(count)])}
        finally:
            ex.close()
    imported = sorted(int(p.stem) for p in probe.glob("*.imported"))
    return out, imported, ex


def test_forked_workers_inherit_the_warm_up_and_not_the_stop_handlers(tmp_path, monkeypatch):
    out, imported, ex = _states("fork", tmp_path, monkeypatch)
    main = os.getpid()
    assert ex.methods == ["fork"] and len(out) == 4
    assert imported == [main]                    # the job's modules were imported once, here
    assert jobs.WARMED == [main]                 # the parent's warm-up ran once
    for state in out.values():
        assert state["ppid"] == main and state["pid"] != main and state["probe"]
        assert state["warmed"] == [main, state["pid"]]  # inherited, then its own (cheap) one
        assert state["handlers"] == ["SIG_DFL", "SIG_DFL", "default_int"]
        assert state["blocked"] == []
    assert not signal.pthread_sigmask(signal.SIG_BLOCK, []) & STOPS  # the parent's mask back
    assert not multiprocessing.active_children()


def test_spawned_workers_import_for_themselves(tmp_path, monkeypatch, default_sigint):
    out, imported, ex = _states("spawn", tmp_path, monkeypatch)
    workers = {s["pid"] for s in out.values()}
    assert ex.methods == ["spawn"] and jobs.WARMED == []  # no warm-up in the parent
    assert set(imported) >= workers and os.getpid() not in imported
    for state in out.values():
        assert state["warmed"] == [state["pid"]] and state["probe"]
        assert state["handlers"] == ["SIG_DFL", "SIG_DFL", "default_int"]


def _collect(ex, job_list):
    try:
        return {o.key: o for o in ex.run(job_list)}
    finally:
        ex.close()


def test_dead_forked_worker_is_retried_once(tmp_path):
    names = ["a", "victim", "b", "c"]
    ex = ProcessExecutor(2, method="fork")
    out = _collect(ex, [Job(n, jobs.die_once, (str(tmp_path / "m"), n)) for n in names])
    assert {k: o.value for k, o in out.items()} == {n: n for n in names}
    assert out["victim"].attempts == 2 and not out["victim"].error
    assert ex.methods[0] == "fork" and len(ex.methods) >= 2  # a new pool after the death
    assert not multiprocessing.active_children()


def test_forked_worker_dying_twice_fails_only_its_job():
    ex = ProcessExecutor(2, method="fork")
    out = _collect(ex, [Job(n, jobs.always_die, n) for n in ("a", "victim", "b")])
    assert out["victim"].error and out["victim"].value is None
    assert out["a"].value == "a" and out["b"].value == "b"


def test_same_results_forked_and_spawned():
    job_list = [Job(f"S{i}", jobs.seeded_sum, (42, f"S{i}")) for i in range(6)]
    forked = _collect(ProcessExecutor(2, method="fork"), job_list)
    spawned = _collect(ProcessExecutor(2, method="spawn"), job_list)
    assert {k: o.value for k, o in forked.items()} == {k: o.value for k, o in spawned.items()}


def test_start_method_forks_only_a_single_threaded_process(monkeypatch):
    monkeypatch.delenv(START_ENV, raising=False)
    code = "from synth_cli.pipeline.executor import start_method; print(start_method())"
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    env.pop(START_ENV, None)
    alone = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env=env, check=True).stdout.strip()
    assert alone == "fork"
    stop = threading.Event()
    thread = threading.Thread(target=stop.wait)
    thread.start()
    try:
        assert start_method() == "spawn"             # another thread might hold a lock
    finally:
        stop.set()
        thread.join()
    monkeypatch.setenv(START_ENV, "spawn")
    assert start_method() == "spawn" and start_method("fork") == "fork"
    monkeypatch.setenv(START_ENV, "vfork")
    with pytest.raises(ConfigError, match=START_ENV):
        ProcessExecutor(2)


def test_a_pool_replacing_a_broken_one_is_spawned(tmp_path, monkeypatch):
    """Only the first pool forks by default: a replacement starts while the run's results
    file is open (here: the pool after the death and the victim's pool of its own)."""
    import synth_cli.pipeline.executor as executor

    monkeypatch.delenv(START_ENV, raising=False)
    monkeypatch.setattr(executor, "_threads", lambda: 1)  # as in `synth run` before its pool
    names = ["a", "victim", "b", "c"]
    ex = ProcessExecutor(2)
    out = _collect(ex, [Job(n, jobs.die_once, (str(tmp_path / "m"), n)) for n in names])
    assert {k: o.value for k, o in out.items()} == {n: n for n in names}
    assert ex.methods[0] == "fork" and set(ex.methods[1:]) == {"spawn"}
    assert not multiprocessing.active_children()
