"""Task files: the examples load, and every kind of bad input is one clear ConfigError line."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from synth_cli.dof import TaskDoF
from synth_cli.errors import ConfigError
from synth_cli.task import CsvSamples, Hessian, Profile, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"
EXAMPLES = {"planar_pick_place.yaml": TaskDoF.PLANAR, "scara_pick_place.yaml": TaskDoF.SCHOENFLIES,
            "handling_3t3r.yaml": TaskDoF.GENERAL}


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_examples_load(name):
    task = load_task(TASKS / name)
    assert task.dof is EXAMPLES[name]
    assert task.n_samples == 1000
    assert len(task.trajectory.poses) >= 3
    assert task.trajectory.profile is Profile.QUINTIC
    assert task.solver.starts == 8 and task.solver.candidates == 3
    assert task.source == (TASKS / name).resolve()


MINIMAL = {"name": "t", "dof": "3T1R",
           "trajectory": {"waypoints": [[0.4, 0, 0, 0], [0.4, 0.2, 0.1, 1.0]]}}


def write(tmp_path: Path, data, name="task.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_minimal_task_gets_defaults(tmp_path):
    task = load_task(write(tmp_path, MINIMAL))
    assert task.gravity_m_s2 == (0.0, 0.0, -9.81)
    assert task.solver.hessian is Hessian.EXACT
    assert task.joint_limits.revolute_rad[1] == pytest.approx(math.radians(170))
    assert task.payload.mass_kg == 0.0
    assert task.catalogs.motors is None


def test_full_fields_and_pi_expressions(tmp_path):
    (tmp_path / "motors.yaml").write_text("[]\n")
    data = dict(MINIMAL, n_samples=50, seed=7, gravity_m_s2=[0, -9.81, 0],
                payload={"mass_kg": 2.0, "com_m": [0, 0, 0.1],
                         "inertia_kgm2": [[0.1, 0, 0], [0, 0.2, 0], [0, 0, 0.3]]},
                base={"x_m": [-0.1, 0.1], "yaw_free": False, "yaw_rad": "pi/2"},
                joint_limits={"revolute_rad": ["-pi", "pi"]},
                solver={"hessian": "limited-memory", "keypoints": 12},
                catalogs={"motors": "motors.yaml"})
    task = load_task(write(tmp_path, data))
    assert task.payload.inertia_kgm2[2][2] == 0.3
    assert task.base.yaw_rad == pytest.approx(math.pi / 2)
    assert task.joint_limits.revolute_rad == (-math.pi, math.pi)
    assert task.solver.hessian is Hessian.LIMITED_MEMORY and task.solver.keypoints == 12
    assert task.catalogs.motors == (tmp_path / "motors.yaml").resolve()
    assert task.seed == 7 and task.n_samples == 50


def test_csv_trajectory(tmp_path):
    (tmp_path / "path.csv").write_text("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n")
    task = load_task(write(tmp_path, dict(MINIMAL, trajectory={"csv": "path.csv"})))
    assert isinstance(task.trajectory, CsvSamples)


def _with(key_path: str, value):
    data = yaml.safe_load(yaml.safe_dump(MINIMAL))
    node = data
    keys = key_path.split(".")
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    node[keys[-1]] = value
    return data


@pytest.mark.parametrize("key_path, value, expected", [
    ("colour", "red", "colour: unknown key"),
    ("solver.strats", 3, "solver.strats: unknown key"),
    ("dof", "4T2R", "dof: unknown DoF '4T2R'"),
    ("n_samples", 1, "n_samples: 1 out of range (must be >= 2)"),
    ("n_samples", 10.5, "n_samples: expected an integer"),
    ("seed", "abc", "seed: expected an integer"),
    ("gravity_m_s2", [0, -9.81], "gravity_m_s2: expected 3 numbers, got 2"),
    ("payload.mass_kg", -1, "payload.mass_kg: -1 out of range"),
    ("payload.inertia_kgm2", [1, 0, 0, -1, 0, 1], "not positive semi-definite"),
    ("base.x_m", [0.2, -0.2], "base.x_m: lower bound 0.2 above upper bound -0.2"),
    ("base.yaw_free", "yes", "base.yaw_free: expected true or false"),
    ("trajectory.durations_s", [-1.0], "trajectory.durations_s[0]: -1 out of range"),
    ("trajectory.durations_s", [1.0, 2.0], "expected 1 durations (one per segment)"),
    ("trajectory.profile", "cubic", "trajectory.profile: unknown value 'cubic'"),
    ("trajectory.max_velocity_m_s", 0, "trajectory.max_velocity_m_s: 0 out of range"),
    ("trajectory.waypoints", [[0.4, 0, 0, 0], [0.4, 0.2, 0.1]],
     "trajectory.waypoints[1]: a 3T1R waypoint is [x, y, z, yaw] (4 numbers), got 3 numbers"),
    ("trajectory.waypoints", [[0.4, 0, 0, 0]], "at least 2 poses"),
    ("solver.hessian", "newton", "solver.hessian: unknown value"),
    ("conditioning.max_condition", 0.5, "conditioning.max_condition: 0.5 out of range"),
    ("catalogs.gears", "missing.yaml", "catalogs.gears: file not found"),
    ("trajectory.csv", "missing.csv", "trajectory: give exactly one of waypoints and csv"),
])
def test_bad_input_is_one_line_naming_file_and_key(tmp_path, key_path, value, expected):
    path = write(tmp_path, _with(key_path, value))
    with pytest.raises(ConfigError) as info:
        load_task(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ")
    assert expected in message
    assert "\n" not in message


def test_missing_required_and_missing_file(tmp_path):
    data = dict(MINIMAL)
    del data["trajectory"]
    with pytest.raises(ConfigError, match="trajectory: missing"):
        load_task(write(tmp_path, data))
    with pytest.raises(ConfigError, match="nothere.yaml: file not found"):
        load_task(tmp_path / "nothere.yaml")
    (tmp_path / "bad.yaml").write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match=r"bad.yaml: line \d+: invalid YAML"):
        load_task(tmp_path / "bad.yaml")


def test_csv_with_n_samples_and_missing_csv(tmp_path):
    (tmp_path / "path.csv").write_text("t,x,y,z,roll,pitch,yaw\n")
    with pytest.raises(ConfigError, match="n_samples: not allowed with trajectory.csv"):
        load_task(write(tmp_path, dict(MINIMAL, n_samples=10, trajectory={"csv": "path.csv"})))
    with pytest.raises(ConfigError, match="trajectory.csv: file not found"):
        load_task(write(tmp_path, dict(MINIMAL, trajectory={"csv": "nope.csv"})))
