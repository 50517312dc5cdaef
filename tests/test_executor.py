"""Executors: same results in-process and on worker processes; dead workers cost one job."""

from __future__ import annotations

import pytest

import jobs_for_tests as jobs
from synth_cli.errors import ConfigError
from synth_cli.pipeline.executor import (InlineExecutor, Job, ProcessExecutor, connect_dask,
                                         make_executor)


def _collect(executor, job_list):
    return {o.key: o for o in executor.run(job_list)}


def test_identical_results_inline_and_pool():
    names = [f"S{i}" for i in range(6)]
    job_list = [Job(n, jobs.seeded_sum, (42, n)) for n in names]
    inline = _collect(InlineExecutor(), job_list)
    pool = _collect(ProcessExecutor(2), job_list)
    assert {k: o.value for k, o in inline.items()} == {k: o.value for k, o in pool.items()}
    assert len(set(o.value for o in inline.values())) == 6


def test_dead_worker_is_retried_once(tmp_path):
    names = ["a", "victim", "b", "c"]
    out = _collect(ProcessExecutor(2), [Job(n, jobs.die_once, (str(tmp_path / "m"), n))
                                        for n in names])
    assert {k: o.value for k, o in out.items()} == {n: n for n in names}
    assert out["victim"].attempts == 2 and not out["victim"].error


def test_worker_dying_twice_fails_only_its_job():
    names = ["a", "victim", "b"]
    out = _collect(ProcessExecutor(2), [Job(n, jobs.always_die, n) for n in names])
    assert out["victim"].error and out["victim"].value is None
    assert out["a"].value == "a" and out["b"].value == "b"


def test_exception_in_a_job_is_an_outcome():
    out = _collect(ProcessExecutor(2), [Job(n, jobs.raises, n) for n in ("ok", "bad")])
    assert "a bug in one job" in out["bad"].error and out["ok"].value == "ok"


def test_bad_options():
    with pytest.raises(ConfigError):
        make_executor(0, None)
    with pytest.raises(ConfigError):
        connect_dask("http://127.0.0.1:1")
    assert isinstance(make_executor(1, None), InlineExecutor)


def test_scheduler_that_does_not_answer_fails_fast():
    """Something listens but is no Dask scheduler: a clear error within seconds, no hang."""
    import socket
    import time

    pytest.importorskip("distributed")
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(5)
    port = server.getsockname()[1]
    start = time.monotonic()
    try:
        with pytest.raises(ConfigError, match="cannot connect"):
            connect_dask(f"tcp://127.0.0.1:{port}", timeout_s=2.0)
    finally:
        server.close()
    assert time.monotonic() - start < 30  # generous: the point is that it returns at all
