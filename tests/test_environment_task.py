"""The task's environment: and bodies: keys: parsing, defaults and bad input."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from synth_cli.bodies import BodySettings, Environment, ShapeKind, SpaceKind
from synth_cli.cli.main import main
from synth_cli.task import build_trajectory, load_task

ROOT = Path(__file__).resolve().parents[1]
SCARA = ROOT / "tasks" / "scara_pick_place.yaml"
ENV = {"safety_distance_m": 0.02, "floor_z_m": -0.1,
       "obstacles": [{"name": "crate", "kind": "box", "size_m": [0.2, 0.2, 0.3],
                      "position_m": [0.45, 0.0, 0.0], "rpy_rad": [0, 0, 0.3]},
                     {"kind": "cylinder", "radius_m": 0.05, "length_m": 0.5,
                      "position_m": [0.0, 0.6, 0.2]},
                     {"kind": "sphere", "radius_m": 0.1, "position_m": [-0.5, 0, 0.3]}],
       "installation_space": {"kind": "cylinder", "position_m": [0, 0], "radius_m": 1.0,
                              "z_range_m": [-0.2, 0.9]}}


def _task(tmp_path, env=None, bodies=None, name="t.yaml"):
    doc = yaml.safe_load(SCARA.read_text())
    doc["catalogs"] = {k: str((SCARA.parent / v).resolve()) for k, v in doc["catalogs"].items()}
    if env is not None:
        doc["environment"] = env
    if bodies is not None:
        doc["bodies"] = bodies
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc))
    return path


def test_defaults_and_a_full_environment(tmp_path):
    plain = load_task(_task(tmp_path))
    assert plain.environment == Environment() and plain.environment.empty
    assert plain.bodies == BodySettings() and plain.bodies.self_collision
    t = load_task(_task(tmp_path, ENV, {"link_radius_m": 0.03, "tool_radius_m": 0.01,
                                        "payload_radius_m": 0.05, "self_collision": False},
                        name="e.yaml"))
    env = t.environment
    assert [o.kind for o in env.obstacles] == [ShapeKind.BOX, ShapeKind.CYLINDER,
                                               ShapeKind.SPHERE]
    assert env.obstacles[0].name == "crate" and env.obstacles[1].name == "cylinder1"
    assert env.obstacles[1].size_m == (0.05, 0.5)
    assert env.space.kind is SpaceKind.CYLINDER and env.space.radius_m == 1.0
    assert env.floor_z_m == -0.1 and env.safety_distance_m == 0.02
    assert t.bodies.link_radius_m == 0.03 and not t.bodies.self_collision
    build_trajectory(t)


def _set(env, path, value):
    env = copy.deepcopy(env)
    node = env
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return env


@pytest.mark.parametrize("env,bodies,needle", [
    (_set(ENV, ("obstacles", 0, "kind"), "cone"), None,
     "environment.obstacles[0].kind: unknown body kind 'cone'"),
    (_set(ENV, ("obstacles", 2, "radius_m"), -0.1), None, "environment.obstacles[2].radius_m"),
    (_set(ENV, ("obstacles", 0, "size_m"), [0.2, -0.2, 0.3]), None, "size_m[1]"),
    (None, {"link_radius_m": -0.01}, "bodies.link_radius_m"),
    (None, {"drive_radius_m": 0.03}, "bodies.drive_length_m"),
    (None, {"tube": 1}, "bodies.tube"),
    (_set(ENV, ("installation_space", "radius_m"), 0.4), None,
     "environment.installation_space: does not contain the trajectory"),
    (_set(ENV, ("installation_space",), {"kind": "box", "position_m": [0, 0, 0],
                                         "size_m": [2, 2, 0.2]}), None,
     "environment.installation_space: does not contain the trajectory"),
    (_set(ENV, ("obstacles", 2, "position_m"), [0.45, -0.3, 0.0]), None,
     "environment.obstacles[2]: the trajectory starts inside obstacle 'sphere2'"),
    (_set(ENV, ("floor_z_m",), 0.05), None, "environment.floor_z_m"),
    (_set(ENV, ("installation_space", "kind"), "cone"), None,
     "unknown installation space kind"),
    (_set(ENV, ("safety_distance_m",), -1), None, "environment.safety_distance_m"),
])
def test_bad_environment_one_line_exit_2(tmp_path, capsys, env, bodies, needle):
    path = _task(tmp_path, env, bodies)
    out = tmp_path / "r.h5"
    for args in (["check", str(path)], ["run", str(path), "-o", str(out)]):
        code = main(args)
        err = capsys.readouterr().err
        lines = [line for line in err.splitlines() if line.strip()]
        assert code == 2 and len(lines) == 1 and needle in lines[0], err
        assert lines[0].startswith("synth: error:")
    assert not out.exists()


def test_check_describes_the_environment(tmp_path, capsys):
    assert main(["check", str(_task(tmp_path, ENV))]) == 0
    out = capsys.readouterr().out
    assert "obstacle crate: box 0.2 x 0.2 x 0.3 m at (0.45, 0, 0) m" in out
    assert "floor: solid below z = -0.1 m" in out
    assert "installation space: vertical cylinder r 1 m" in out
    assert "self-collision on; safety distance 20 mm" in out
    assert main(["check", str(_task(tmp_path, name="plain.yaml"))]) == 0
    assert "environment: none" in capsys.readouterr().out
