"""Cheap infeasibility: when no sampled design reaches every keypoint inside the limits, the
structure is infeasible without IPOPT (default `fallback_starts: 0`); `fallback_starts: F`
restores the F unscreened IPOPT starts; a negative count is bad input."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from synth_cli.errors import ConfigError
from synth_cli.kinematics import examples, synthesize
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _cramped(fallback: int | None = None):
    """The planar example with joint ranges no design can follow the trajectory in."""
    task = load_task(TASKS / "planar_pick_place.yaml")
    solver = task.solver if fallback is None else dataclasses.replace(task.solver,
                                                                      fallback_starts=fallback)
    return dataclasses.replace(
        task, solver=solver,
        joint_limits=dataclasses.replace(task.joint_limits, revolute_rad=(-0.05, 0.05)))


def test_no_screened_start_means_infeasible_without_ipopt():
    task = _cramped()
    assert task.solver.fallback_starts == 0
    res = synthesize(examples.planar_rrr(), task, np.random.default_rng(1),
                     trajectory=build_trajectory(task))
    assert not res.feasible and res.starts == ()
    assert "reaches every keypoint inside the limits" in res.reason


def test_fallback_starts_run_ipopt_from_unscreened_designs():
    task = _cramped(2)
    res = synthesize(examples.planar_rrr(), task, np.random.default_rng(1),
                     trajectory=build_trajectory(task))
    assert len(res.starts) == 2 and not any(s.screened for s in res.starts)
    assert not res.feasible


def test_negative_fallback_starts_is_rejected(tmp_path):
    import yaml

    task_file = Path(__file__).parent / "resources" / "tiny_2t1r.yaml"
    raw = yaml.safe_load(task_file.read_text())
    raw.setdefault("solver", {})["fallback_starts"] = -1
    assert "catalogs" not in raw
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(raw))
    with pytest.raises(ConfigError, match="fallback_starts"):
        load_task(bad)


def test_stop_after_failures_ends_the_multistart_early():
    """The cramped task with fallback starts: both fail alike, so F = 1 stops after one."""
    task = _cramped(2)
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver,
                                                                stop_after_failures=1))
    res = synthesize(examples.planar_rrr(), task, np.random.default_rng(1),
                     trajectory=build_trajectory(task))
    assert len(res.starts) == 1 and not res.feasible
    normal = load_task(TASKS / "planar_pick_place.yaml")
    normal = dataclasses.replace(normal, solver=dataclasses.replace(normal.solver,
                                                                    stop_after_failures=1))
    ok = synthesize(examples.planar_rrr(), normal, np.random.default_rng(1),
                    trajectory=build_trajectory(normal))
    assert ok.feasible and len(ok.starts) == normal.solver.starts   # converged: no stop
