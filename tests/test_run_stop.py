"""One writer per results file, and stopping a run: SIGTERM, SIGHUP, SIGKILL, a second run on
the same output, failed structures. The runs are held after their first finished structure by
the SYNTH_TEST_HOLD hook (synth_cli/pipeline/signals.py), so every interrupt lands mid-run."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess

import pytest

from synth_cli.cli.main import main
from synth_cli.errors import ConfigError
from synth_cli.results import ResultsReader, Status, StructureResult
from synth_cli.results.lock import OutputLock
from test_pipeline import HELD_S, NAMES, SYNTH, TASK, _wait_for, _worker_pids, digest, run


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One uninterrupted in-process run, as in test_pipeline."""
    tmp = tmp_path_factory.mktemp("ref")
    assert run(tmp, "ref.h5", "--workers", "1") == 0
    return tmp / "ref.h5"


def _gone(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/status") as f:
            return any(line.split()[:2] == ["State:", "Z"] for line in f)  # a zombie has ended
    except FileNotFoundError:
        return True


def start_held(tmp_path, out, workers=1):
    """A run held after its first finished structure (until `hold` is removed or a signal)."""
    hold = tmp_path / "hold"
    hold.touch()
    cmd = [*SYNTH, "run", str(TASK), "-o", str(out), "--structures", NAMES, "--workers",
           str(workers), "--no-progress", "--cache", str(tmp_path / "cache")]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "SYNTH_TEST_HOLD": str(hold)})
    parts = out.with_name(out.name + ".parts")
    assert _wait_for(lambda: parts.is_dir() and any(parts.glob("*.h5")) and out.exists()
                     or proc.poll() is not None, HELD_S)
    assert proc.poll() is None, proc.communicate()
    return proc, cmd, hold


def test_second_run_on_the_same_output_is_refused(reference, tmp_path, capsys):
    out = tmp_path / "c.h5"
    proc, cmd, hold = start_held(tmp_path, out)
    try:
        parts = sorted(p.name for p in out.with_name("c.h5.parts").iterdir())
        before = out.read_bytes()
        for extra in (["--resume"], ["--overwrite"], []):
            assert main(["run", str(TASK), "-o", str(out), "--structures", NAMES,
                         "--no-progress", "--workers", "1", *extra]) == 2
            err = capsys.readouterr().err
            assert err.count("\n") == 1 and f"process {proc.pid} on host" in err, err
            assert sorted(p.name for p in out.with_name("c.h5.parts").iterdir()) == parts
            assert out.read_bytes() == before
        # readers do not take the lock: they see the complete, shorter file of the run
        assert main(["show", str(out), "--format", "json"]) == 0
        assert len(json.loads(capsys.readouterr().out)) == 1
    finally:
        hold.unlink()
        _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert digest(out) == digest(reference)
    assert not out.with_name("c.h5.lock").exists()


def test_stale_lock_of_a_sigkilled_run_does_not_stop_resume(reference, tmp_path):
    out = tmp_path / "k.h5"
    proc, cmd, _ = start_held(tmp_path, out, workers=2)
    workers = _worker_pids(proc.pid)
    assert workers
    proc.kill()
    proc.communicate(timeout=30)
    lock = out.with_name("k.h5.lock")
    assert json.loads(lock.read_text())["pid"] == proc.pid  # left behind
    assert _wait_for(lambda: all(_gone(p) for p in workers), 30), "pool workers outlived it"
    resumed = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert digest(out) == digest(reference)
    assert not lock.exists()


@pytest.mark.parametrize("sig,workers", [(signal.SIGTERM, 2), (signal.SIGHUP, 1)])
def test_stop_signal_keeps_results_and_resume_completes(reference, tmp_path, sig, workers):
    out = tmp_path / "t.h5"
    proc, cmd, _ = start_held(tmp_path, out, workers=workers)
    pool = _worker_pids(proc.pid)
    assert len(pool) == (workers if workers > 1 else 0)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 128 + sig, err
    assert "Traceback" not in err and "--resume" in err and signal.Signals(sig).name in err
    assert all(_gone(p) for p in pool), "a pool worker outlived the run"
    r = ResultsReader(out)
    assert not r.attrs["complete"] and r.names
    assert not out.with_name("t.h5.lock").exists()
    resumed = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert digest(out) == digest(reference)


def test_lock_from_another_host_is_refused_with_its_holder(tmp_path):
    results = tmp_path / "r.h5"
    lock = tmp_path / "r.h5.lock"
    lock.write_text(json.dumps({"pid": 4242, "host": "elsewhere.example", "started": 0}))
    with pytest.raises(ConfigError, match="process 4242 on host elsewhere.example.*remove"):
        OutputLock(results).acquire()
    lock.unlink()
    with OutputLock(results):
        info = json.loads(lock.read_text())
        assert info["pid"] == os.getpid() and info["host"] == socket.gethostname()
        with pytest.raises(ConfigError, match=f"process {os.getpid()}"):
            OutputLock(results).acquire()
    assert not lock.exists()
    # a lock file of this host whose process is gone (no flock held) is taken over
    lock.write_text(json.dumps({"pid": 999999999, "host": socket.gethostname(), "started": 0}))
    with OutputLock(results):
        assert json.loads(lock.read_text())["pid"] == os.getpid()


def test_failed_structures_give_exit_status_1_after_the_results(tmp_path, monkeypatch, capsys):
    from synth_cli.pipeline import run as run_module

    real = run_module.default_job()

    def job(spec):
        if spec.structure == "S3RRP1":
            return StructureResult(name=spec.structure, status=Status.FAILED,
                                   message="RuntimeError: broken on purpose")
        return real(spec)
    monkeypatch.setattr(run_module, "default_job", lambda: job)
    out = tmp_path / "f.h5"
    with pytest.raises(SystemExit) as exc:
        main(["run", str(TASK), "-o", str(out), "--structures", NAMES, "--workers", "1",
              "--no-progress", "--cache", str(tmp_path / "cache")])
    assert exc.value.code == 1
    captured = capsys.readouterr()
    assert "1 failed" in captured.out and "1 of 3 structures failed" in captured.err
    r = ResultsReader(out)
    assert r.attrs["complete"] and sorted(r.names) == sorted(NAMES.split(","))
    assert dict((n, s) for n, s, _ in r.ranking)["S3RRP1"] == Status.FAILED.value
    assert not out.with_name("f.h5.parts").exists()
