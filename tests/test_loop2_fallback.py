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
    task = _cramped(2)  # every fallback start: the first ends infeasible, so the stop is off
    task = dataclasses.replace(task, solver=dataclasses.replace(task.solver,
                                                                stop_after_infeasible=0))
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


_STARTS = {}


def _stubbed_statuses(monkeypatch, statuses, infeasible):
    """synthesize on the tiny planar task with IPOPT replaced by a stub whose starts end with
    `statuses` in turn (the screened starts drawn once); returns the statuses of the starts
    that ran."""
    from synth_cli.kinematics import activeset, multistart

    calls = []

    def stub(problem, kin, x0, lbx, ubx, p, **kw):
        calls.append(statuses[len(calls)])
        return activeset.Run(calls[-1], 10, 0.0, 1.0, np.asarray(x0), 1, 0)

    def starts(problem, kin, rng, n, fallback):
        if n not in _STARTS:
            _STARTS[n] = real_starts(problem, kin, rng, n, fallback)
        return _STARTS[n]
    real_starts = multistart.generate_starts
    monkeypatch.setattr(multistart, "solve_start", stub)
    monkeypatch.setattr(multistart, "generate_starts", starts)
    task = load_task(Path(__file__).parent / "resources" / "tiny_2t1r.yaml")
    solver = dataclasses.replace(task.solver, starts=len(statuses))
    if infeasible is not None:  # None: the default (the tiny task does not set the key)
        solver = dataclasses.replace(solver, stop_after_infeasible=infeasible)
    task = dataclasses.replace(task, solver=solver)
    res = synthesize(examples.planar_rrr(), task, np.random.default_rng(1),
                     trajectory=build_trajectory(task))
    assert [s.status.value for s in res.starts] == calls
    assert len(_STARTS[len(statuses)][0]) == len(statuses)  # every start was screened
    return calls


IPD, CAP, OK = ("Infeasible_Problem_Detected", "Maximum_Iterations_Exceeded",
                "Solve_Succeeded")


def test_stop_after_infeasible_stops_when_starts_are_infeasible_before_any_converged(
        monkeypatch):
    assert _stubbed_statuses(monkeypatch, [IPD] * 6, 2) == [IPD] * 2
    assert _stubbed_statuses(monkeypatch, [IPD] * 6, 3) == [IPD] * 3
    assert _stubbed_statuses(monkeypatch, [IPD] * 6, 0) == [IPD] * 6  # 0: never
    # starts at the iteration cap in between do not count, nor stop it
    statuses = [CAP, IPD, CAP, IPD, IPD, IPD]
    assert _stubbed_statuses(monkeypatch, statuses, 2) == statuses[:4]


def test_stop_after_infeasible_ignores_the_iteration_cap_and_converged_starts(monkeypatch):
    # with bodies a start at the cap is no sign of infeasibility (docs/performance.md)
    for statuses in ([CAP] * 6, [IPD] + [CAP] * 5, [OK, IPD, IPD, IPD, IPD, IPD],
                     [IPD, OK, IPD, IPD, IPD, IPD], [CAP, OK, IPD, IPD, CAP, IPD]):
        assert _stubbed_statuses(monkeypatch, statuses, 2) == statuses


def test_stop_after_infeasible_by_default_stops_at_the_first_infeasible_start(monkeypatch):
    # the default is 1 (docs/performance.md "Issue 15: stop after the first infeasible
    # start"): no start after one that ended infeasible before any converged
    assert _stubbed_statuses(monkeypatch, [IPD, OK, OK, OK, OK, OK], None) == [IPD]
    assert _stubbed_statuses(monkeypatch, [CAP, IPD, OK, OK, OK, OK], None) == [CAP, IPD]
    statuses = [OK, IPD, IPD, CAP, OK, IPD]  # after a converged start: every start
    assert _stubbed_statuses(monkeypatch, statuses, None) == statuses
    # a task that sets 2 keeps the rule of before (a converged start after one infeasible)
    statuses = [IPD, OK, IPD, IPD, IPD, IPD]
    assert _stubbed_statuses(monkeypatch, statuses, 2) == statuses
