"""`synth_cli.bodies.design_bodies`: a stored design's bodies reproduce what the results
store (body list, radii, clearance minima) and sit where the inertia model puts the parts."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from synth_cli.bodies import design_bodies, stored_settings
from synth_cli.results import ResultsReader, Status

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _ok(path):
    reader = ResultsReader(path)
    names = [n for n, st, _ in reader.ranking if st == Status.OK.value]
    assert names
    return reader, [reader.structure(n) for n in names]


def test_stored_design_bodies_reproduce_the_stored_clearances(example_results):
    reader, results = _ok(example_results("planar_pick_place"))
    for s in results:
        bodies = design_bodies(s, reader)
        checked = bodies.checked
        assert [b.name for b in checked] == [b["name"] for b in s.bodies], s.name
        np.testing.assert_array_equal([b.radius_m for b in checked],
                                      [b["radius_m"] for b in s.bodies])
        tubes = s.tubes["outer_diameter_m"]
        for b in checked:
            i = int(b.name[4:]) if b.kind == "link" else 0
            if b.kind == "link" and i >= 1 and np.isfinite(tubes[i - 1]):
                assert b.radius_m == pytest.approx(tubes[i - 1] / 2, rel=1e-15)
        cl = bodies.clearances(s.q)
        assert cl.labels == s.clearance_pairs
        np.testing.assert_allclose(cl.minimum(), s.clearance_min_m, atol=1e-9, err_msg=s.name)
        at = cl.values[s.clearance_sample.astype(int), np.arange(len(cl))]  # ties: any sample
        np.testing.assert_allclose(at, s.clearance_min_m, atol=1e-9, err_msg=s.name)
        # the last link's capsule ends at the tool point, which follows the trajectory
        a, b = bodies.world(s.q)
        n = s.q.shape[1]
        last = [x.name for x in bodies.bodies].index(f"link{n}")
        np.testing.assert_allclose(b[:, last], reader.trajectory["position"], atol=1e-8)


def test_housings_are_the_stored_parts_on_the_link_before_the_joint(example_results):
    """Motor and transmission of joint j: the stored sizes, on link j-1, centred at O_j
    (q = 0), along z_j; they do not move when q_j moves (a linear drive stays on its guide)."""
    reader, results = _ok(example_results("planar_pick_place"))
    for s in results:
        bodies = design_bodies(s, reader)
        n = s.q.shape[1]
        housings = [b for b in bodies.bodies if not b.checked]
        assert len(housings) == 2 * n
        frames = bodies.link_frames(np.zeros((1, n)))[0]
        for b in housings:
            j = int(b.name[5:b.name.index("_")])
            part = b.kind
            assert b.link == j - 1 and b.shape == "cylinder"
            assert 2 * b.radius_m == pytest.approx(s.drives[f"{part}_diameter_m"][j - 1])
            assert b.length_m == pytest.approx(s.drives[f"{part}_length_m"][j - 1])
            rel = np.linalg.inv(frames[j - 1]) @ frames[j]
            np.testing.assert_allclose((b.a + b.b) / 2, rel[:3, 3], atol=1e-12)
            axis = (b.b - b.a) / b.length_m
            assert abs(axis @ rel[:3, 2]) == pytest.approx(1.0)
        q = s.q[:2].copy()
        a0, _ = bodies.world(q)
        for j in range(1, n + 1):
            moved = q.copy()
            moved[:, j - 1] += 0.3
            a1, _ = bodies.world(moved)
            for k, b in enumerate(bodies.bodies):
                if not b.checked and b.link == j - 1:
                    np.testing.assert_allclose(a1[:, k], a0[:, k], atol=1e-12)


def test_stored_settings_read_back_the_task_sections():
    """The root attribute `environment` (as the pipeline writes it) and the task's payload
    read back as the task's own settings and environment."""
    from synth_cli.pipeline.run import environment_json, normalized_task_text
    from synth_cli.task.load import load_task

    task = load_task(TASKS / "scara_cell.yaml")
    fake = SimpleNamespace(attrs={"environment": environment_json(task)},
                           task_text=normalized_task_text(task))
    got = stored_settings(fake)
    assert got.settings == task.bodies
    assert got.environment == task.environment
    assert got.payload_com_m == tuple(task.payload.com_m)
    empty = stored_settings(SimpleNamespace(attrs={}, task_text="{}"))
    assert empty.environment.empty and empty.payload_com_m == (0.0, 0.0, 0.0)
