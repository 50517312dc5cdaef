"""Runs that do not fit: too many samples for the memory (refused before anything starts), a
full disk while the results are written (one line, exit status 74, no temporary file, the
shards kept, --resume completes), a full regressor-cache disk (a warning, the run goes on)."""

from __future__ import annotations

import errno
import os
import shutil
import subprocess

import numpy as np
import pytest
import yaml

from synth_cli.cli.main import main
from synth_cli.errors import ConfigError
from synth_cli.regressors import RegressorCache, regressor_stack
from synth_cli.regressors import cache as cache_module
from synth_cli.results import ResultsReader
from synth_cli.task import load_task
from synth_cli.task import memory
from test_pipeline import NAMES, SYNTH, TASK, digest, run
from test_regressor_cache import G, _case

ENOSPC = OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ref")
    assert run(tmp, "ref.h5", "--workers", "1") == 0
    return tmp / "ref.h5"


def _task(tmp_path, **changes):
    data = yaml.safe_load(TASK.read_text())
    data.update(changes)
    for key in [k for k, v in changes.items() if v is None]:
        del data[key]
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_too_many_samples_are_refused_before_anything_starts(tmp_path, capsys):
    task = _task(tmp_path, n_samples=1_000_000_000)
    out = tmp_path / "out"
    out.mkdir()
    assert main(["run", str(task), "-o", str(out / "r.h5"), "--workers", "2"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "n_samples: 1000000000 samples need at least" in err, err
    assert "TB of memory (2 structures at once" in err
    assert list(out.iterdir()) == []
    assert main(["check", str(task)]) == 2
    assert "need at least" in capsys.readouterr().err


def test_csv_rows_count_against_the_memory(tmp_path, monkeypatch, capsys):
    rows = [f"{0.01 * i},0.5,{0.001 * i},0,0,0,0" for i in range(500)]
    csv = tmp_path / "samples.csv"
    csv.write_text("t,x,y,z,roll,pitch,yaw\n" + "\n".join(rows))  # no final newline
    assert memory.csv_rows(csv) == 500
    csv.write_text("t,x,y,z,roll,pitch,yaw\n" + "\n".join(rows) + "\n")
    assert memory.csv_rows(csv) == 500
    data = yaml.safe_load(TASK.read_text())
    data["trajectory"] = {"csv": str(csv)}
    data.pop("n_samples")
    task_path = tmp_path / "csv_task.yaml"
    task_path.write_text(yaml.safe_dump(data))
    task = load_task(task_path)
    memory.check_memory(task, 3, 10, 2)  # 500 samples fit on this machine
    per_sample = 2 * memory.job_bytes_per_sample(3) + memory.main_bytes_per_sample(3, 10)
    memory.check_memory(task, 3, 10, 2, available=500 * per_sample)  # the bound is inclusive
    with pytest.raises(ConfigError, match="trajectory.csv: 500 samples need at least"):
        memory.check_memory(task, 3, 10, 2, available=500 * per_sample - 1)
    monkeypatch.setattr(memory, "available_bytes", lambda: 100_000)
    assert main(["run", str(task_path), "-o", str(tmp_path / "r.h5")]) == 2
    assert "trajectory.csv: 500 samples" in capsys.readouterr().err
    assert not (tmp_path / "r.h5").exists() and not (tmp_path / "r.h5.lock").exists()


def test_estimate_is_a_lower_bound_of_the_stacks():
    """The numbers the estimate counts per sample include the stored stacks of a 6R robot."""
    chain, rho, t, q, qd, qdd = _case("lwr", 50)
    stack = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=False)
    stored = stack.phi_beta.nbytes + stack.phi_wrench.nbytes
    assert stored <= 50 * memory.job_bytes_per_sample(chain.n)
    assert 50 * memory.job_bytes_per_sample(chain.n) <= 3 * stored  # and not far above them


def _no_debris(folder):
    return [p.name for p in folder.rglob(".*.tmp")]


@pytest.mark.parametrize("where", ["rebuild", pytest.param("shard", marks=pytest.mark.slow)])
def test_full_disk_while_writing_results(reference, tmp_path, monkeypatch, capsys, where):
    from synth_cli.results import writer as writer_module

    calls = {"n": 0}
    real_file = writer_module.ResultsWriter._write_file

    def full_file(self, tmp, complete):
        calls["n"] += 1
        if calls["n"] == 2:  # the first rebuild succeeds, the second finds the disk full
            raise ENOSPC
        real_file(self, tmp, complete)

    real_open = open

    def full_open(path, mode="r", *args, **kwargs):  # the shard's temporary file
        if "w" in mode and str(path).endswith(".tmp") and ".parts" in str(path):
            calls["n"] += 1
            if calls["n"] == 2:
                real_open(path, mode).close()
                raise ENOSPC
        return real_open(path, mode, *args, **kwargs)
    if where == "rebuild":
        monkeypatch.setattr(writer_module.ResultsWriter, "_write_file", full_file)
        monkeypatch.setattr(writer_module.ResultsWriter, "add",  # every add rebuilds
                            lambda self, r: (self._write_shard(r),
                                             self.results.__setitem__(r.name, r),
                                             self.rebuild(complete=False)))
    else:
        monkeypatch.setattr(writer_module, "open", full_open, raising=False)
    with pytest.raises(SystemExit) as exc:
        run(tmp_path, "d.h5", "--workers", "1")
    assert exc.value.code == 74
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert "No space left on device" in err and "--resume" in err and str(tmp_path) in err
    assert _no_debris(tmp_path) == []
    parts = sorted(p.name for p in (tmp_path / "d.h5.parts").glob("*.h5"))
    assert len(parts) == (2 if where == "rebuild" else 1)
    assert not (tmp_path / "d.h5.lock").exists()
    monkeypatch.undo()
    assert run(tmp_path, "d.h5", "--workers", "1", "--resume") == 0
    assert digest(tmp_path / "d.h5") == digest(reference)


def _mount_tmpfs(folder, size):
    folder.mkdir()
    try:
        done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs",
                               str(folder)], capture_output=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        done = None
    if done is None or done.returncode != 0:
        pytest.skip("cannot mount a small tmpfs here (needs root)")


def test_full_tmpfs_while_writing_results(reference, tmp_path):
    fs = tmp_path / "fs"
    _mount_tmpfs(fs, "96k")
    try:
        out = fs / "r.h5"
        cmd = [*SYNTH, "run", str(TASK), "-o", str(out), "--structures", NAMES, "--workers",
               "1", "--no-progress", "--cache", str(tmp_path / "cache")]
        full = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        assert full.returncode == 74, full.stderr
        assert full.stderr.count("\n") == 1 and "No space left on device" in full.stderr
        assert "--resume" in full.stderr and _no_debris(fs) == []
        assert any((fs / "r.h5.parts").glob("*.h5"))
        subprocess.run(["mount", "-o", "remount,size=8m", str(fs)], check=True)
        resumed = subprocess.run([*cmd, "--resume"], capture_output=True, text=True,
                                 timeout=600)
        assert resumed.returncode == 0, resumed.stderr
        assert digest(out) == digest(reference)
    finally:
        subprocess.run(["umount", "-l", str(fs)], capture_output=True)


def test_full_regressor_cache_disk_warns_once_and_goes_on(tmp_path, monkeypatch, caplog):
    chain, rho, t, q, qd, qdd = _case("scara", 60)
    cache = RegressorCache(tmp_path / "cache")
    real_open = os.fdopen

    def full(fd, mode="r", *args, **kwargs):  # the entry's temporary file
        real_open(fd, mode).close()
        raise ENOSPC
    monkeypatch.setattr(cache_module.os, "fdopen", full)
    monkeypatch.setattr(cache_module, "_UNWRITABLE", set())
    with caplog.at_level("WARNING"):
        first = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=cache)
        second = regressor_stack(chain, rho, 1.01 * q, qd, qdd, G, t, cache=cache)
    warned = [r for r in caplog.records if "going on without storing" in r.getMessage()]
    assert len(warned) == 1 and "No space left on device" in warned[0].getMessage()
    monkeypatch.undo()
    direct = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=False)
    np.testing.assert_array_equal(first.phi_beta, direct.phi_beta)
    assert second.phi_beta.shape == first.phi_beta.shape
    assert list((tmp_path / "cache").rglob("*.tmp")) == [] and not any(
        (tmp_path / "cache").rglob("*.h5"))


def test_full_cache_tmpfs_run_goes_on(reference, tmp_path):
    """Regressor and compiled-code caches on a full disk: one warning each, the same results
    (the compiled functions run on CasADi's virtual machine instead: rounding may differ)."""
    fs = tmp_path / "cachefs"
    _mount_tmpfs(fs, "64k")
    try:
        (fs / "filler").write_bytes(b"\0" * 60_000)
        out = tmp_path / "c.h5"
        done = subprocess.run([*SYNTH, "run", str(TASK), "-o", str(out), "--structures", NAMES,
                               "--workers", "1", "--no-progress", "--cache", str(fs / "reg")],
                              capture_output=True, text=True, timeout=600,
                              env={**os.environ, "SYNTH_CACHE_DIR": str(fs)})
        assert done.returncode == 0, done.stderr
        assert done.stderr.count("going on without storing regressor stacks") == 1, done.stderr
        assert done.stderr.count("going on with CasADi's virtual machine") == 1, done.stderr
        assert "Traceback" not in done.stderr
    finally:
        subprocess.run(["umount", "-l", str(fs)], capture_output=True)
        shutil.rmtree(fs, ignore_errors=True)
    got, ref = ResultsReader(out), ResultsReader(reference)
    assert got.attrs["complete"]
    assert [(n, s) for n, s, _ in got.ranking] == [(n, s) for n, s, _ in ref.ranking]
    np.testing.assert_allclose([o for *_, o in got.ranking], [o for *_, o in ref.ranking],
                               rtol=1e-6)
