"""Bad input: synth either accepts it or says so in one line with exit status 2, never a
traceback, and touches no output. Property-based: random mutations of the example task and
catalog files."""

from __future__ import annotations

import copy
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from synth_cli.catalog import DEFAULT_DIR
from synth_cli.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
TASK = ROOT / "tests" / "resources" / "tiny_2t1r.yaml"
EXAMPLES = sorted((ROOT / "tasks").glob("*.yaml"))

BAD_VALUES = st.sampled_from([None, "", "abc", -1, 0, 1, -0.5, 1e308, float("nan"), float("inf"),
                              True, [], [1], [1, 2, 3, 4, 5, 6, 7], {}, {"x": 1}, "pi/2",
                              "-1e-9", 10**30, [["a"]]])


def _paths(node, prefix=()):
    """Every key path of a nested YAML document (lists indexed)."""
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _mutate(doc, path, action, value):
    doc = copy.deepcopy(doc)
    if not path:
        return value if action == "replace" else doc
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    key = path[-1]
    if action == "delete":
        del parent[key]
    elif action == "replace":
        parent[key] = value
    elif action == "unknown_key" and isinstance(parent, dict):
        parent[f"{key}_typo"] = value
    return doc


def _one_line_or_ok(code: int, err: str) -> None:
    assert code in (0, 2), f"exit status {code}: {err}"
    assert "Traceback" not in err
    if code == 2:
        lines = [line for line in err.splitlines() if line.strip()]
        assert len(lines) == 1, err
        assert lines[0].startswith(("synth: error:", "Error:")), err


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_task_files(tmp_path_factory, data, capsys):
    example = data.draw(st.sampled_from([TASK, *EXAMPLES]))
    doc = yaml.safe_load(example.read_text())
    paths = list(_paths(doc))
    path = data.draw(st.sampled_from(paths))
    action = data.draw(st.sampled_from(["delete", "replace", "unknown_key"]))
    value = data.draw(BAD_VALUES)
    folder = tmp_path_factory.mktemp("task")
    target = folder / "task.yaml"
    target.write_text(yaml.safe_dump(_mutate(doc, path, action, value)))
    code = main(["check", str(target)])
    _one_line_or_ok(code, capsys.readouterr().err)


CATALOGS = ["motors", "gears", "linear_drives", "tubes"]


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_mutated_catalog_files(tmp_path_factory, data, capsys):
    kind = data.draw(st.sampled_from(CATALOGS))
    doc = yaml.safe_load((DEFAULT_DIR / f"{kind}.yaml").read_text())
    path = data.draw(st.sampled_from(list(_paths(doc))))
    action = data.draw(st.sampled_from(["delete", "replace", "unknown_key"]))
    value = data.draw(BAD_VALUES | st.sampled_from(["-3 kg", "0 Nm", "12 parsecs", "1e400 kg"]))
    folder = tmp_path_factory.mktemp("cat")
    for name in CATALOGS:
        shutil.copy(DEFAULT_DIR / f"{name}.yaml", folder / f"{name}.yaml")
    (folder / f"{kind}.yaml").write_text(yaml.safe_dump(_mutate(doc, path, action, value)))
    task = yaml.safe_load(TASK.read_text())
    task["catalogs"] = {name: str(folder / f"{name}.yaml") for name in CATALOGS}
    (folder / "task.yaml").write_text(yaml.safe_dump(task))
    code = main(["check", str(folder / "task.yaml")])
    _one_line_or_ok(code, capsys.readouterr().err)


def _synth(*args, cwd=None):
    proc = subprocess.run([sys.executable, "-m", "synth_cli", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)
    return proc.returncode, proc.stderr


@pytest.mark.parametrize("args,needle", [
    (["run", "missing.yaml"], "file not found"),
    (["run", str(TASK), "--workers", "0"], "--workers"),
    (["run", str(TASK), "--structures", "S9XYZ1"], "S9XYZ1"),
    (["run", str(TASK), "--scheduler", "http://127.0.0.1:1"], "--scheduler"),
    (["run", str(TASK), "--resume", "--overwrite"], "exclude"),
    (["run", str(TASK), "-o", "/nonexistent-folder/r.h5"], "does not exist"),
    (["check", str(ROOT / "README.md")], "README.md"),
    (["show", "missing.h5"], "no such results file"),
    (["export-urdf", "missing.h5", "S3RRR1", "-o", "x.urdf"], "no such results file"),
    (["structures", "4T2R"], "4T2R"),
    (["table", "--format", "xml"], "xml"),
])
def test_bad_options_one_line_exit_2(tmp_path, args, needle):
    code, err = _synth(*args, cwd=tmp_path)
    _one_line_or_ok(code, err)
    assert code == 2 and needle in err
    assert not list(tmp_path.iterdir()), "no output may be written"


def test_scheduler_that_does_not_answer(tmp_path):
    """Nothing listens there: a clear error within seconds, no output file."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    code, err = _synth("run", str(TASK), "--scheduler", f"tcp://127.0.0.1:{port}", cwd=tmp_path)
    _one_line_or_ok(code, err)
    assert code == 2 and "cannot connect" in err
    assert not list(tmp_path.iterdir())


def test_csv_trajectory_with_a_broken_row(tmp_path, capsys):
    csv = tmp_path / "traj.csv"
    csv.write_text("t,x,y,z,roll,pitch,yaw\n0,0.5,0.1,0,0,0,0\n0.5,0.5,0.2,0,0,0,0\n"
                   "1.0,0.5,oops,0,0,0,0\n1.5,0.4,0.2,0,0,0,0\n")
    task = yaml.safe_load(TASK.read_text())
    task["trajectory"] = {"csv": str(csv)}
    task.pop("n_samples")
    (tmp_path / "task.yaml").write_text(yaml.safe_dump(task))
    assert main(["check", str(tmp_path / "task.yaml")]) == 2
    assert "row 4" in capsys.readouterr().err


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write into read-only folders")
def test_unwritable_output_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    code, err = _synth("run", str(TASK), "-o", str(ro / "r.h5"))
    assert code == 2 and "not writable" in err


def test_unknown_key_suggests_the_right_one(tmp_path, capsys):
    task = yaml.safe_load(TASK.read_text())
    task["payloda"] = task.pop("payload")
    (tmp_path / "task.yaml").write_text(yaml.safe_dump(task))
    assert main(["check", str(tmp_path / "task.yaml")]) == 2
    err = capsys.readouterr().err
    assert "payloda: unknown key (did you mean 'payload'?)" in err and str(tmp_path) in err
