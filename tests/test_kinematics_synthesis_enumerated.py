"""Loop 2 on enumerated structures: each example task is feasible for several structures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from synth_cli.symbolic import build_model
from synth_cli.task import build_trajectory, load_task

structures = pytest.importorskip("synth_cli.structures")
if not hasattr(structures, "enumerate_structures"):
    pytest.skip("no structure enumerator", allow_module_level=True)

from synth_cli.kinematics import synthesize  # noqa: E402

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _run(task_file: str, names: list[str] | None, limit: int | None = None):
    task = load_task(TASKS / task_file)
    traj = build_trajectory(task)
    listed = list(structures.enumerate_structures(task.dof))
    chosen = [s for s in listed if names is None or s.name in names][:limit]
    results = [synthesize(s, task, np.random.default_rng([task.seed, i]), trajectory=traj)
               for i, s in enumerate(chosen)]
    return task, traj, results


def _fk_ok(task, traj, cand) -> bool:
    fk = build_model(cand.chain).fk.map(traj.n)
    _, t_ee = fk(cand.q.T, np.tile(cand.rho_vector[:, None], (1, traj.n)))
    t_ee = np.asarray(t_ee).reshape(4, traj.n, 4).transpose(1, 0, 2)
    pos, rot = t_ee[:, :3, 3], t_ee[:, :3, :3]
    nt = task.dof.n_translations
    # only the yaw is prescribed for 2T1R/3T1R: compare the rotation relative to the start
    rel, rel_des = rot @ rot[0].T, traj.rotation @ traj.rotation[0].T
    return (np.abs(pos[:, :nt] - traj.position_m[:, :nt]).max() < 1e-8
            and np.abs(rel - rel_des).max() < 1e-8)


def test_scara_task_feasible_for_several_enumerated_structures():
    task, traj, results = _run("scara_pick_place.yaml",
                               ["S4RRPR1", "S4PRRR1", "S4RPRR1", "S4PPPR1"])
    feasible = [r for r in results if r.feasible]
    assert len(results) >= 3 and len(feasible) >= 3, [(r.structure, r.reason) for r in results]
    for r in feasible:
        assert _fk_ok(task, traj, r.candidates[0])


def test_planar_task_with_prismatic_last_joints():
    """S3RPP1's last frame has a vertical x axis: the yaw must come from a horizontal axis."""
    task, traj, results = _run("planar_pick_place.yaml", ["S3RPP1", "S3RRR1"])
    assert [r.feasible for r in results] == [True, True], [r.reason for r in results]
    for r in results:
        assert all(_fk_ok(task, traj, c) for c in r.candidates)


@pytest.mark.slow
@pytest.mark.parametrize("task_file, minimum", [("planar_pick_place.yaml", 5),
                                                ("scara_pick_place.yaml", 20)])
def test_every_structure_planar_and_schoenflies(task_file, minimum):
    task, traj, results = _run(task_file, None)
    feasible = [r for r in results if r.feasible]
    assert len(feasible) >= minimum
    for r in feasible:
        assert _fk_ok(task, traj, r.candidates[0])
