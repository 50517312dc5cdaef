"""`synth run` end to end on a small task: results, reproducibility across executors, resume
after SIGKILL and SIGINT, and the URDF of the result against the stored torques."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from synth_cli.cli.main import main
from synth_cli.export.urdf import joint_limits_of, read_armature, to_urdf
from synth_cli.results import ResultsReader, Status
from synth_cli.results.robot import chain_of
from synth_cli.symbolic import build_model, compiled

TASK = Path(__file__).parent / "resources" / "tiny_2t1r.yaml"
NAMES = "S3RRR1,S3RRP1,S3PRR1"
SYNTH = [sys.executable, "-m", "synth_cli"]


def digest(path) -> dict:
    """Everything stored per structure except timings: arrays, names, status, messages."""
    out = {}
    with h5py.File(path, "r") as f:
        out["ranking"] = [x.decode() if isinstance(x, bytes) else x
                          for x in f["ranking/names"][()]]
        out["task"] = f["task"][()]
        for name, g in f["structures"].items():
            attrs = {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                     for k, v in g.attrs.items()
                     if not k.startswith("time_") and k not in ("attempts", "sha256")}
            arrays = {}
            g.visititems(lambda k, d: arrays.__setitem__(k, _value(d[()]))
                         if isinstance(d, h5py.Dataset) else None)
            out[name] = (attrs, arrays)
    return out


def _value(x):
    if isinstance(x, np.ndarray) and x.dtype.kind == "O":
        return tuple(v.decode() if isinstance(v, bytes) else v for v in x.ravel())
    return x.tobytes() if isinstance(x, np.ndarray) else x


def run(tmp_path, out="r.h5", *extra, cache=True):
    args = ["run", str(TASK), "-o", str(tmp_path / out), "--structures", NAMES, "--no-progress",
            *extra]
    if cache:
        args += ["--cache", str(tmp_path / "cache")]
    return main(args)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One uninterrupted in-process run (workers = 1), shared by the comparisons."""
    tmp = tmp_path_factory.mktemp("ref")
    assert run(tmp, "ref.h5", "--workers", "1") == 0
    return tmp / "ref.h5"


def test_results_file_layout_and_kinematics(reference):
    r = ResultsReader(reference)
    assert r.attrs["format"] == "synth-results" and r.attrs["complete"]
    assert sorted(r.names) == sorted(NAMES.split(","))
    ok = [n for n, s, _ in r.ranking if s == Status.OK.value]
    assert ok, "the tiny task must be feasible for some structure"
    objectives = [o for _, s, o in r.ranking if s == Status.OK.value]
    assert objectives == sorted(objectives)
    for name in ok:
        s = r.structure(name)
        chain, rho = chain_of(s)
        model = build_model(chain)
        _, t_ee = compiled(model.fk)(s.q, rho)
        # 2T1R: x, y are task coordinates; z is free (self-collision avoidance may stack the
        # links at different heights, moving the tool plane)
        np.testing.assert_allclose(t_ee[:, :2, 3], r.trajectory["position"][:, :2], atol=1e-8)
        # the task's twist (vx, vy, wz of 2T1R) from J(q) qd
        twist = np.einsum("kij,kj->ki", compiled(model.jacobian)(s.q, rho), s.qd)
        ref = np.hstack([r.trajectory["velocity"], r.trajectory["angular_velocity"]])
        np.testing.assert_allclose(twist[:, [0, 1, 5]], ref[:, [0, 1, 5]], atol=1e-7)
        assert s.tau.shape == s.q.shape and s.delta.shape == (10 * s.q.shape[1],)
        assert len(s.motor) == s.q.shape[1]
        assert all(np.nanmin(m) >= -1e-9 for m in s.margins.values())


def test_urdf_of_the_result_reproduces_stored_torques(reference, tmp_path):
    pin = pytest.importorskip("pinocchio")
    r = ResultsReader(reference)
    name = r.names[0]
    s = r.structure(name)
    assert main(["export-urdf", str(reference), name, "-o", str(tmp_path / "robot.urdf")]) == 0
    text = (tmp_path / "robot.urdf").read_text()
    limits = joint_limits_of(s, json.loads(r.task_text))
    assert text == to_urdf(s, limits)
    assert all(lo <= q.min() and q.max() <= hi for (lo, hi, _, _), q in zip(limits, s.q.T))
    assert [e for _, _, e, _ in limits] == list(s.limits["peak_torque"])
    model = pin.buildModelFromXML(text)
    arm = read_armature(text)
    model.armature[:] = [arm[f"joint{i + 1}"] for i in range(model.nv)]
    model.gravity = pin.Motion(r.gravity, np.zeros(3))
    data = model.createData()
    tau = np.array([pin.rnea(model, data, q, qd, qdd) for q, qd, qdd in
                    zip(s.q, s.qd, s.qdd)])
    np.testing.assert_allclose(tau, s.tau, atol=1e-9 * np.abs(s.tau).max())


def test_two_workers_give_identical_results(reference, tmp_path):
    assert run(tmp_path, "two.h5", "--workers", "2") == 0
    assert digest(tmp_path / "two.h5") == digest(reference)


def test_refuses_to_overwrite_and_other_seed_differs(reference, tmp_path, capsys):
    target = tmp_path / "r.h5"
    target.write_bytes(reference.read_bytes())
    before = target.read_bytes()
    assert run(tmp_path, "r.h5", "--workers", "1") == 2
    assert "--overwrite" in capsys.readouterr().err and target.read_bytes() == before
    assert run(tmp_path, "r.h5", "--workers", "1", "--resume", "--seed", "4") == 2
    assert target.read_bytes() == before
    assert run(tmp_path, "r.h5", "--workers", "1", "--overwrite", "--seed", "4") == 0
    assert digest(target) != digest(reference)


HELD_S = 540.0  # how long a test waits for a held run's first structure (the hold: 600 s)


def _wait_for(predicate, timeout_s=120.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


@pytest.mark.parametrize("after_shards", [0, 1, 2])
def test_sigkill_then_resume_equals_uninterrupted(reference, tmp_path, after_shards):
    out = tmp_path / "k.h5"
    parts = tmp_path / "k.h5.parts"
    cmd = [*SYNTH, "run", str(TASK), "-o", str(out), "--structures", NAMES, "--workers", "1",
           "--no-progress", "--cache", str(tmp_path / "cache")]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        assert _wait_for(lambda: parts.is_dir() and len(list(parts.glob("*.h5"))) >= after_shards
                         or proc.poll() is not None)
        if after_shards:
            time.sleep(0.2 * after_shards)  # land somewhere inside the next structure
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(30)
    if out.exists():  # whatever is on disk opens
        ResultsReader(out)
    resumed = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert digest(out) == digest(reference)
    assert not parts.exists()


def test_sigint_stops_cleanly_and_says_how_to_resume(reference, tmp_path):
    """The run is held after its first structure (SYNTH_TEST_HOLD) until the interrupt comes."""
    out = tmp_path / "i.h5"
    parts = tmp_path / "i.h5.parts"
    hold = tmp_path / "hold"
    hold.touch()
    cmd = [*SYNTH, "run", str(TASK), "-o", str(out), "--structures", NAMES, "--workers", "1",
           "--no-progress", "--cache", str(tmp_path / "cache")]
    # SIGINT as at a terminal: a test run started as a shell's background job (`cmd &`, nohup)
    # inherits SIGINT ignored, and a Python started so never raises KeyboardInterrupt
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "SYNTH_TEST_HOLD": str(hold)},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    # held: the first structure's shard and the results file are written (under load the
    # first structure can take minutes; the hold lasts up to 10)
    assert _wait_for(lambda: parts.is_dir() and any(parts.glob("*.h5")) and out.exists()
                     or proc.poll() is not None, HELD_S)
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert "--resume" in err and "after 1 of 3 structures" in err
    r = ResultsReader(out)
    assert not r.attrs["complete"] and len(r.names) == 1
    assert subprocess.run([*cmd, "--resume"], capture_output=True, timeout=600).returncode == 0
    assert digest(out) == digest(reference)


def test_interrupt_while_the_final_file_is_written(reference, tmp_path, monkeypatch, capsys):
    """Ctrl-C after the last structure, while the complete file is written: exit 130 with the
    resume hint, no temporary file left, the file on disk opens, and --resume finishes it."""
    from synth_cli.results import writer as writer_module

    real = writer_module.ResultsWriter._write_file
    real_update = writer_module._Snapshot.update

    def interrupted(self, tmp, complete):
        if complete:
            real(self, tmp, complete)  # the complete file is built when the interrupt comes
            raise KeyboardInterrupt
        real(self, tmp, complete)

    def interrupted_update(self, results, ranked, complete=False):  # the final file's path
        data = real_update(self, results, ranked, complete)
        if complete:
            raise KeyboardInterrupt
        return data
    monkeypatch.setattr(writer_module.ResultsWriter, "_write_file", interrupted)
    monkeypatch.setattr(writer_module._Snapshot, "update", interrupted_update)
    with pytest.raises(SystemExit) as exc:
        run(tmp_path, "f.h5", "--workers", "1")
    assert exc.value.code == 130
    err = capsys.readouterr().err
    assert "--resume" in err and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []
    ResultsReader(tmp_path / "f.h5")
    monkeypatch.setattr(writer_module.ResultsWriter, "_write_file", real)
    monkeypatch.setattr(writer_module._Snapshot, "update", real_update)
    assert run(tmp_path, "f.h5", "--workers", "1", "--resume") == 0
    assert digest(tmp_path / "f.h5") == digest(reference)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dask_cluster(tmp_path):
    distributed = pytest.importorskip("distributed")
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    bindir = Path(sys.executable).parent
    dask = str(bindir / "dask") if (bindir / "dask").exists() else "dask"
    env = {**os.environ, "MALLOC_MMAP_THRESHOLD_": "4194304"}
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, start_new_session=True, env=env)]
    procs.append(subprocess.Popen([dask, "worker", addr, "--nworkers", "2", "--nthreads", "1",
                                   "--host", "127.0.0.1", "--no-dashboard"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                  start_new_session=True, env=env))
    client = None
    try:
        deadline = time.monotonic() + 60
        while client is None:
            try:
                client = distributed.Client(addr, timeout="2s")
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.3)
        client.wait_for_workers(2, timeout=60)
        yield addr
    finally:
        if client is not None:
            client.close()
        for p in procs:
            os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


def test_dask_cluster_gives_identical_results(reference, tmp_path, dask_cluster):
    assert run(tmp_path, "dask.h5", "--scheduler", dask_cluster) == 0
    assert digest(tmp_path / "dask.h5") == digest(reference)


def test_show_json(reference, capsys):
    assert main(["show", str(reference), "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == ResultsReader(reference).names
    name = rows[0]["name"]
    assert main(["show", str(reference), "--structure", name, "--format", "json"]) == 0
    detail = json.loads(capsys.readouterr().out)
    assert detail["name"] == name and len(detail["joints"]) == 3
    r = ResultsReader(reference).structure(name)
    for i, joint in enumerate(detail["joints"]):  # use of the drive's limits, by hand
        tau = r.tau[:, i]
        assert joint["use_peak_torque"] == pytest.approx(
            np.abs(tau).max() / r.limits["peak_torque"][i], rel=1e-12)
        assert joint["use_rated_torque"] == pytest.approx(
            np.sqrt(np.mean(tau**2)) / r.limits["rated_torque"][i], rel=1e-12)
        assert joint["use_max_speed"] == pytest.approx(
            np.abs(r.qd[:, i]).max() / r.limits["max_speed"][i], rel=1e-12)
    # the parts: a tube or none per link, drive masses and housings per joint, mass breakdown
    assert [link["link"] for link in detail["links"]] == [1, 2, 3]
    for link in detail["links"]:
        i = link["link"] - 1
        if link["tube"] is None:
            assert not np.isfinite(r.tubes["outer_diameter_m"][i])
        else:
            assert link["tube"]["mass_kg"] == r.tubes["mass_kg"][i]
            assert link["tube"]["material"] == r.material == "Al 6061-T6"
    assert [d["motor_mass_kg"] for d in detail["drives"]] == list(r.drives["motor_mass_kg"])
    assert detail["mass"]["total_kg"] == pytest.approx(sum(
        detail["mass"][k] for k in ("drives_kg", "tubes_kg", "payload_kg")), rel=1e-12)
    assert main(["show", str(reference), "--structure", name]) == 0
    text = capsys.readouterr().out
    assert "max|tau|" in text and "tightest margin" in text
    assert "tube: outer diameter x wall" in text and "mass: drives" in text
    # three rows each: drive table, tubes per link, drive masses per joint
    assert sum(line.strip().startswith(("1 ", "2 ", "3 ")) for line in text.splitlines()) == 9


def test_plot_writes_pngs(reference, tmp_path):
    assert main(["plot", str(reference), "-o", str(tmp_path / "plots")]) == 0
    files = sorted(p.name for p in (tmp_path / "plots").glob("*.png"))
    assert "ranking.png" in files and len(files) >= 5
    assert all((tmp_path / "plots" / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for f in files)


def _worker_pids(parent: int) -> list[int]:
    """Worker processes of a `synth run --workers N`: forked children (the parent's command
    line) or spawned ones (`spawn_main`), not spawn's resource tracker."""
    def ps(*args):
        return subprocess.run(["ps", "-ww", "-o", "pid=,args=", *args],
                              capture_output=True, text=True).stdout.splitlines()

    own = [line.split(None, 1)[1] for line in ps("-p", str(parent)) if len(line.split()) > 1]
    return [int(line.split()[0]) for line in ps("--ppid", str(parent))
            if ("spawn_main" in line and "resource_tracker" not in line)
            or line.split(None, 1)[1:] == own]


def test_killed_worker_costs_nothing(reference, tmp_path):
    """A worker killed mid-run: its structure is rerun, the results equal the reference."""
    out = tmp_path / "w.h5"
    cmd = [*SYNTH, "run", str(TASK), "-o", str(out), "--structures", NAMES, "--workers", "2",
           "--no-progress", "--cache", str(tmp_path / "cache")]
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "TMPDIR": str(tmp)})
    # a structure is running (its marker file exists) on one of the two workers
    assert _wait_for(lambda: any(tmp.glob("synth-jobs-*/*.running")) or proc.poll() is not None)
    victims = _worker_pids(proc.pid)
    assert victims and proc.poll() is None
    os.kill(victims[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, err
    assert digest(out) == digest(reference)
    attempts = [ResultsReader(out).structure(n).attempts for n in NAMES.split(",")]
    assert max(attempts) == 2, attempts


@pytest.mark.slow
def test_sigterm_with_a_dask_scheduler_cancels_and_resumes(reference, tmp_path, dask_cluster):
    """SIGTERM while a --scheduler run is held: exit 143 with the resume hint, none of its
    structures left on the cluster, --resume completes the file."""
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "dt.h5"
    hold = tmp_path / "hold"
    hold.touch()
    cmd = [*SYNTH, "run", str(TASK), "-o", str(out), "--structures", NAMES, "--scheduler",
           dask_cluster, "--no-progress", "--cache", str(tmp_path / "cache")]
    # SIGINT as at a terminal: a test run started as a shell's background job (`cmd &`, nohup)
    # inherits SIGINT ignored, and a Python started so never raises KeyboardInterrupt
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "SYNTH_TEST_HOLD": str(hold)},
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    parts = tmp_path / "dt.h5.parts"
    assert _wait_for(lambda: parts.is_dir() and any(parts.glob("*.h5")) and out.exists()
                     or proc.poll() is not None)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143 and "--resume" in err and "Traceback" not in err, err
    with distributed.Client(dask_cluster, timeout="10s") as client:
        def synth_tasks():
            return client.run_on_scheduler(
                lambda dask_scheduler: [str(k) for k in dask_scheduler.tasks
                                        if str(k).startswith("synth-")])
        assert _wait_for(lambda: not synth_tasks(), 30), synth_tasks()
    hold.unlink()
    resumed = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert digest(out) == digest(reference)

def test_stored_clearances_with_the_selected_tubes(reference):
    """Every ok design clears by the safety distance on every sample with its selected tube
    radii: the stored per-pair minima equal a recomputation from the stored q (exact
    distances) and Coal finds no pair closer than the safety distance."""
    from synth_cli.bodies import BodySettings, RobotBodies, frames_at
    from tests.test_bodies_coal import capsule, coal_distance
    pytest.importorskip("coal")
    r = ResultsReader(reference)
    env = json.loads(h5py.File(reference, "r").attrs["environment"])
    safety = env["environment"]["safety_distance_m"]
    for name in [n for n, s, _ in r.ranking if s == Status.OK.value]:
        s = r.structure(name)
        assert s.bodies and len(s.clearance_pairs) == len(s.clearance_min_m)
        chain, rho = chain_of(s)
        bodies = RobotBodies(chain, BodySettings(**env["bodies"]))
        assert bodies.names == [b["name"] for b in s.bodies]
        radii = np.array([b["radius_m"] for b in s.bodies])
        a, b = bodies.endpoints(*frames_at(build_model(chain), s.q, rho))
        cl = bodies.clearances(a, b, None, radii=radii)
        assert cl.labels == s.clearance_pairs
        np.testing.assert_allclose(cl.minimum(), s.clearance_min_m, atol=1e-9)
        assert s.clearance_min_m.min() >= safety - 1e-6
        idx = {n: i for i, n in enumerate(bodies.names)}
        for k in range(0, s.q.shape[0], 9):
            for p, o in s.clearance_pairs:
                i, j = idx[p], idx[o]
                d = coal_distance(*capsule(a[k, i], b[k, i], radii[i]),
                                  *capsule(a[k, j], b[k, j], radii[j]))
                assert d >= safety - 1e-6


def test_show_lists_the_tightest_clearances(reference, capsys):
    r = ResultsReader(reference)
    name = [n for n, s, _ in r.ranking if s == Status.OK.value][0]
    s = r.structure(name)
    assert main(["show", str(reference), "--structure", name]) == 0
    out = capsys.readouterr().out
    k = int(np.argmin(s.clearance_min_m))
    body, other = s.clearance_pairs[k]
    line = next(x for x in out.splitlines() if "tightest clearances" in x)
    following = out.splitlines()[out.splitlines().index(line) + 1]
    assert body in following and other in following
    assert f"{1000 * s.clearance_min_m[k]:.1f} mm" in following
    assert main(["show", str(reference), "--structure", name, "--format", "json"]) == 0
    detail = json.loads(capsys.readouterr().out)
    assert detail["clearances"][0]["min_clearance_m"] == pytest.approx(s.clearance_min_m[k])
    assert detail["bodies"] == s.bodies
