"""The example tasks' best designs against the independent Pinocchio reference.

Each example task (tasks/*.yaml, shortened as in example_runs.py) runs with accuracy reporting
on (`accuracy: {}`: no limit, so loop 3 picks what it picks without it), restricted to its best
structures (`synth run --structures`; the rankings in docs/performance.md and README.md). For
every stored design, at the samples where the quintic trajectory is at rest (the loads are then
gravity and payload only), the stored tool-point deviation is compared with the same robot in
Pinocchio with virtual spring joints (tests/stiffness_reference.py: a spring per gear with the
catalog curve, 12 rigid pieces per tube joined by 6-DoF springs, static equilibrium) within
2 %. The design is rebuilt from the stored part names and tube sizes; its delta must equal the
stored one, and synth's model at those samples the stored deviation, so the check is of the
stored numbers.
"""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from example_runs import TASKS, small_task
from synth_cli.chain import JointType
from synth_cli.cli.main import main
from synth_cli.results import ResultsReader

pytest.importorskip("pinocchio")

# (task, its best structures: the full examples' best and the short run's); the default suite
# keeps the planar best (about 10 s); the others took 20-100 s each at load 7-9 on 2 cores
EXAMPLES = [
    ("planar_pick_place", "S3RRR1"),
    pytest.param("planar_pick_place", "S3RRP1", marks=pytest.mark.slow),
    pytest.param("scara_pick_place", "S4RRPR1,S4PRRR1", marks=pytest.mark.slow),
    pytest.param("scara_cell", "S4RRPR1", marks=pytest.mark.slow),
    pytest.param("handling_3t3r", "S6RRRRRR9,S6RRRRRR10", marks=pytest.mark.slow),
    pytest.param("handling_3t3r_floor", "S6RRRRRR9,S6RRRRRR10", marks=pytest.mark.slow),
]


def _run(name, structures, tmp_path):
    task = small_task(name, tmp_path)
    doc = yaml.safe_load(task.read_text())
    doc["accuracy"] = {}
    task.write_text(yaml.safe_dump(doc))
    out = tmp_path / f"{name}.h5"
    assert main(["run", str(task), "-o", str(out), "--structures", structures, "--workers",
                 "1", "--no-progress", "--cache", str(tmp_path / "cache")]) == 0
    return out, doc


def _genome(r, space):
    """The stored design as genes: part indices by name, tube sizes by value."""
    cat = space.catalogs
    genes = []
    for j, t in enumerate(space.types):
        trans = cat.gears if t is JointType.R else cat.linear_drives
        genes += [[m.name for m in cat.motors].index(r.motor[j]),
                  [g.name for g in trans].index(r.gear[j])]
    ods = np.asarray(cat.tubes.outer_diameters_m)
    walls = np.asarray(cat.tubes.wall_thicknesses_m)
    for i in space.tube_links:
        genes += [int(np.flatnonzero(np.isclose(ods, r.tubes["outer_diameter_m"][i]))[0]),
                  int(np.flatnonzero(np.isclose(walls, r.tubes["wall_m"][i]))[0])]
    return np.array(genes)


def _check_structure(r, doc, task_path):
    from stiffness_reference import reference_of
    from synth_cli.pipeline.job import task_catalogs
    from synth_cli.regressors.stack import compute_stack
    from synth_cli.results.robot import chain_of
    from synth_cli.selection import Payload, SelectionSettings, design_problem
    from synth_cli.selection.settings import Accuracy
    from synth_cli.task import load_task

    task = load_task(task_path)
    chain, rho = chain_of(r)
    gravity = np.asarray(task.gravity_m_s2, dtype=float)
    p, i = task.payload, np.asarray(task.payload.inertia_kgm2, dtype=float)
    payload = Payload(p.mass_kg, tuple(p.com_m),
                      (i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2]))
    rest = np.flatnonzero(np.all(r.qd == 0, axis=1) & np.all(r.qdd == 0, axis=1))
    assert rest.size >= 2, "the quintic example trajectories start and end at rest"
    rest = rest[[0, -1]] if rest.size > 2 else rest
    q = r.q[rest]
    z = np.zeros_like(q)
    settings = SelectionSettings(material=task.drivetrain.material, accuracy=Accuracy())
    static = design_problem(compute_stack(chain, rho, q, z, z, gravity), task_catalogs(task),
                            payload, settings)
    genome = _genome(r, static.space)
    X = genome[None]
    np.testing.assert_allclose(static.space.delta(X)[:, 0], r.delta, rtol=1e-9, atol=1e-12)
    tubes = static.space.tube_properties(X)
    c = np.vstack([static.space.quantities(X), np.ones((1, 1))])
    ours = static.evaluate.accuracy.deflection(X, c, tubes, payload=False).total[:, :, 0]
    stored = r.accuracy.deviation_m[rest]
    np.testing.assert_allclose(np.linalg.norm(ours, axis=1), stored, rtol=1e-9)
    for k, t in enumerate(rest):
        ref = reference_of(static, chain, rho, genome, q[k], gravity)
        err = np.linalg.norm(ours[k] - ref) / np.linalg.norm(ref)
        print(f"{r.name} sample {t}: stored {stored[k] * 1e3:.4f} mm, Pinocchio "
              f"{np.linalg.norm(ref) * 1e3:.4f} mm, vector error {err:.3%}")
        assert abs(stored[k] - np.linalg.norm(ref)) <= 0.02 * np.linalg.norm(ref)
        assert err <= 0.02, (ours[k], ref)


@pytest.mark.parametrize("name, structures", EXAMPLES)
def test_example_best_designs_deviation_equals_pinocchio_springs(name, structures, tmp_path):
    out, doc = _run(name, structures, tmp_path)
    reader = ResultsReader(out)
    checked = 0
    for s in structures.split(","):
        r = reader.structure(s)
        if r.status.value != "ok":          # the shortened run may miss a structure
            print(f"{name} {s}: {r.status.value} ({r.message})")
            continue
        _check_structure(r, doc, tmp_path / f"{name}.yaml")
        checked += 1
    assert checked >= 1
    assert (TASKS / f"{name}.yaml").is_file()
