"""Rounds 2 and 3 of loop 2 use the selected sizes as the bodies, and the final design clears
by the safety distance with its real sizes on every sample (recomputed here, and by Coal)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

from synth_cli.bodies import RobotBodies, frames_at
from synth_cli.kinematics import examples, synthesize
from synth_cli.pipeline.bodies import with_sizes
from synth_cli.symbolic import build_model
from synth_cli.task import load_task

coal = pytest.importorskip("coal")
ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "tests" / "resources" / "tiny_2t1r.yaml"


def _coal_clearances(bodies, a, b, radii, step):
    """Smallest Coal distance of every self-collision pair over every `step`-th sample."""
    from tests.test_bodies_coal import capsule, coal_distance
    out = np.inf
    for s in range(0, a.shape[0], step):
        for i, k in bodies.self_pairs:
            out = min(out, coal_distance(*capsule(a[s, i], b[s, i], radii[i]),
                                         *capsule(a[s, k], b[s, k], radii[k])))
    return out


def _real(task, cand, sizes):
    """Bodies with `sizes` (by hand: nominal radius unless named), endpoints, radii."""
    bodies = RobotBodies(cand.chain, task.bodies, task.payload.com_m)
    named = {name: r for name, r, _ in sizes}
    radii = np.array([named.get(n, r) for n, r in zip(bodies.names, bodies.radii)])
    a, b = bodies.endpoints(*frames_at(build_model(cand.chain), cand.q, cand.rho_vector))
    return bodies, a, b, radii


def test_round_two_with_the_selected_radii_clears_where_the_nominal_one_collides():
    """The planar RRR's self-collision constraint is active at its optimum with the nominal
    20 mm links; with tubes of 35 mm radius, the round-2 optimum solved with the nominal radii
    comes closer than the safety distance, the one solved with the selected radii does not."""
    task = load_task(ROOT / "tasks" / "planar_pick_place.yaml")
    task = dataclasses.replace(task, n_samples=300)
    structure = examples.planar_rrr()
    first = synthesize(structure, task, np.random.default_rng(task.seed))
    assert first.feasible, first.reason
    sizes = tuple((f"link{i}", 0.035, 0.0) for i in range(4))  # larger than nominal
    bigger = with_sizes(task, sizes)
    assert [b.radius_m for b in RobotBodies(first.candidates[0].chain, bigger.bodies).bodies
            if b.kind.value == "link"] == [0.035] * 3  # link0 has no body (base at O_1)
    safety = task.environment.safety_distance_m
    warm = (first.candidates[0],)
    nominal = synthesize(structure, task, np.random.default_rng(2), warm_start=warm)
    selected = synthesize(structure, bigger, np.random.default_rng(2), warm_start=warm)
    assert nominal.feasible and selected.feasible, (nominal.reason, selected.reason)
    bodies, a, b, radii = _real(task, nominal.candidates[0], sizes)
    assert bodies.self_pairs
    assert _coal_clearances(bodies, a, b, radii, 1) < safety - 1e-3
    for cand in selected.candidates:
        bodies, a, b, radii = _real(task, cand, sizes)
        assert _coal_clearances(bodies, a, b, radii, 1) >= safety - 1e-6
        # loop 2's own exact check used the selected radii
        assert cand.check.clearances.values.min() >= safety - 1e-6
        np.testing.assert_allclose(cand.check.clearances.values.min(),
                                   _coal_clearances(bodies, a, b, radii, 1), atol=1e-6)


def _spied_run(monkeypatch, name, bodies, environment=None):
    """run_structure on the tiny planar task with `bodies` (and `environment`); the sizes
    loop 2 got per round and (round, best design) of every loop-3 call."""
    import synth_cli.kinematics as kinematics
    import synth_cli.selection as selection
    from synth_cli.pipeline.job import run_structure
    from synth_cli.pipeline.run import JobSpec

    raw = yaml.safe_load(TINY.read_text())
    raw["bodies"] = bodies
    if environment:
        raw["environment"] = environment
    loop2_sizes, loop3_best = [], []
    real_synthesize, real_select = kinematics.synthesize, selection.select_drivetrain

    def spy_synthesize(structure, task, *a, **k):
        loop2_sizes.append({n: (r, length) for n, r, length in task.bodies.sizes_m})
        return real_synthesize(structure, task, *a, **k)

    def spy_select(*a, **k):
        design = real_select(*a, **k)
        loop3_best.append((len(loop2_sizes), design.best))
        return design

    monkeypatch.setattr(kinematics, "synthesize", spy_synthesize)
    monkeypatch.setattr(selection, "select_drivetrain", spy_select)
    result = run_structure(JobSpec(yaml.safe_dump(raw), str(TINY), name, 3, None))
    return result, loop2_sizes, loop3_best


def _coal_all_pairs(result, settings, floor_z_m=None):
    """Smallest Coal distance over every sample and stored pair (bodies and the floor), with
    the stored sizes."""
    from synth_cli.results.robot import chain_of
    from tests.test_bodies_coal import capsule, coal_distance
    chain, rho = chain_of(result)
    sized = dataclasses.replace(settings, sizes_m=tuple(
        (b["name"], b["radius_m"], b["length_m"]) for b in result.bodies))
    bodies = RobotBodies(chain, sized)
    assert bodies.names == [b["name"] for b in result.bodies]
    a, b = bodies.endpoints(*frames_at(build_model(chain), result.q, rho))
    idx = {n: i for i, n in enumerate(bodies.names)}
    r = bodies.radii
    low = np.full(len(result.clearance_pairs), np.inf)
    floor = None if floor_z_m is None else (
        coal.Halfspace(np.array([0.0, 0.0, 1.0]), floor_z_m), coal.Transform3s())
    for s in range(a.shape[0]):
        for k, (p, o) in enumerate(result.clearance_pairs):
            i = idx[p]
            other = floor if o == "floor" else capsule(a[s, idx[o]], b[s, idx[o]], r[idx[o]])
            low[k] = min(low[k], coal_distance(*capsule(a[s, i], b[s, i], r[i]), *other))
    return low


def test_the_pipeline_passes_the_selected_tubes_to_the_next_round(monkeypatch):
    """run_structure: loop 2 of round k + 1 gets the tube outer radii of round k's selection
    (here larger than the nominal 8 mm), and the reported design clears by the safety
    distance with its selected radii on every sample (Coal)."""
    from synth_cli.results import Status

    result, loop2_sizes, loop3_best = _spied_run(monkeypatch, "S3RRP1",
                                                 {"link_radius_m": 0.008})
    assert result.status is Status.OK, result.message
    assert len(loop2_sizes) >= 2 and loop2_sizes[0] == {}  # round 1: nominal
    for k in range(1, len(loop2_sizes)):
        (best,) = [d for r, d in loop3_best if r == k]  # one candidate per round
        expected = {f"link{link}": (od / 2, 0.0) for link, od, _ in best.tubes}
        assert loop2_sizes[k].keys() == expected.keys()
        for n, size in expected.items():
            assert loop2_sizes[k][n] == pytest.approx(size)
        assert min(r for r, _ in expected.values()) > 0.008
    stored = {b["name"]: b["radius_m"] for b in result.bodies}
    tubes = {f"link{i + 1}": od / 2 for i, od in enumerate(result.tubes["outer_diameter_m"])
             if np.isfinite(od)}
    assert tubes and {n: stored[n] for n in tubes} == pytest.approx(tubes)
    assert min(tubes.values()) > 0.008
    task = load_task(TINY)
    low = _coal_all_pairs(result, dataclasses.replace(task.bodies, link_radius_m=0.008))
    assert low.min() >= task.environment.safety_distance_m - 1e-6
    np.testing.assert_allclose(low, result.clearance_min_m, atol=1e-6)


def test_drive_housings_are_the_selected_envelopes(monkeypatch):
    """With drive bodies, round k + 1 and the final check use the selected drives' housing
    envelope (larger motor/gear diameter and length, both centred at O_j): the stored drive
    bodies equal it, and Coal's capsules of those sizes clear on every sample. The floor
    (80 mm below the motion plane, where the vertical housings of joints 2 and 3 hang) makes
    loop 3's housing rows active: drive2 ends within 10 mm of the safety distance."""
    from synth_cli.bodies import BodySettings
    from synth_cli.results import Status

    nominal = {"link_radius_m": 0.01, "drive_radius_m": 0.02, "drive_length_m": 0.04}
    result, loop2_sizes, loop3_best = _spied_run(monkeypatch, "S3RRP1", nominal,
                                                 {"floor_z_m": -0.08})
    assert result.status is Status.OK, result.message
    assert len(loop2_sizes) >= 2 and loop2_sizes[0] == {}
    d = result.drives
    radius = np.maximum(d["motor_diameter_m"], d["transmission_diameter_m"]) / 2
    length = np.maximum(d["motor_length_m"], d["transmission_length_m"])
    stored = {b["name"]: (b["radius_m"], b["length_m"]) for b in result.bodies}
    for j in range(3):
        assert stored[f"drive{j + 1}"] == pytest.approx((radius[j], length[j]))
        assert radius[j] > 0.02  # larger than the nominal housing
    for k in range(1, len(loop2_sizes)):
        assert all(f"drive{j + 1}" in loop2_sizes[k] for j in range(3))
    low = _coal_all_pairs(result, BodySettings(**nominal), -0.08)
    safety = load_task(TINY).environment.safety_distance_m
    assert low.min() >= safety - 1e-6
    np.testing.assert_allclose(low, result.clearance_min_m, atol=1e-6)
    floor = {p: m for (p, o), m in zip(result.clearance_pairs, low) if o == "floor"}
    assert "drive1" not in floor and min(floor["drive2"], floor["drive3"]) < safety + 0.01


def test_sizes_replace_single_bodies():
    """BodySettings.sizes_m changes the named bodies only (a drive's length moves its ends);
    names that are no body are ignored, and the checked pairs stay the same."""
    from synth_cli.bodies import BodySettings
    chain = examples.scara_rrpr().chain()
    nominal = BodySettings(link_radius_m=0.02, drive_radius_m=0.03, drive_length_m=0.1)
    sized = dataclasses.replace(nominal, sizes_m=(("link2", 0.04, 0.0), ("drive3", 0.05, 0.2),
                                                  ("nothing", 1.0, 0.0)))
    a, b = RobotBodies(chain, nominal), RobotBodies(chain, sized)
    assert a.names == b.names and a.self_pairs == b.self_pairs
    for x, y in zip(a.bodies, b.bodies):
        if y.name == "link2":
            assert (y.radius_m, y.length_m) == (0.04, 0.0)
        elif y.name == "drive3":
            assert (y.radius_m, y.length_m, y.point_a, y.point_b) == (
                0.05, 0.2, (0.0, 0.0, -0.1), (0.0, 0.0, 0.1))
        else:
            assert x == y
