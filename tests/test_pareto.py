"""Pareto fronts of a `mass,energy` run: stored per structure and across structures.

Checked by brute force (no stored point dominates another, the global front is exactly the
non-dominated subset of the union) and by re-evaluating every stored design from the stored
kinematics: delta and torques through the regressor stack, mass and energy summed by hand from
the catalog entries named in the file. A resumed run gives the same global front, and a
single-objective run stores no front.
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

from synth_cli.cli.main import main
from synth_cli.pipeline.job import _payload, task_catalogs
from synth_cli.regressors import regressor_stack
from synth_cli.results import ResultsReader, Status
from synth_cli.results.robot import chain_of
from synth_cli.results.writer import ResultsWriter, RunHeader
from synth_cli.selection import SelectionSettings, design_problem
from synth_cli.symbolic import build_model
from synth_cli.task import parse_task

TINY = Path(__file__).parent / "resources" / "tiny_2t1r.yaml"
NAMES = "S3RRR1,S3RRP1,S3PRR1"


def _task_file(tmp, objective: str) -> Path:
    raw = yaml.safe_load(TINY.read_text())
    raw["drivetrain"]["objective"] = objective
    path = tmp / f"tiny_{objective.replace(',', '_')}.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


@pytest.fixture(scope="module")
def multi(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("pareto")
    task = _task_file(tmp, "mass,energy")
    out = tmp / "me.h5"
    assert main(["run", str(task), "-o", str(out), "--structures", NAMES, "--no-progress",
                 "--workers", "1", "--cache", str(tmp / "cache")]) == 0
    return task, out


def _dominates(a, b) -> bool:
    return all(x <= y for x, y in zip(a, b)) and any(x < y for x, y in zip(a, b))


def _fronts(reader):
    return {n: reader.structure(n).pareto for n, s, _ in reader.ranking if s == Status.OK.value}


def test_structure_fronts_are_nondominated_and_hold_the_stored_design(multi):
    reader = ResultsReader(multi[1])
    fronts = _fronts(reader)
    assert fronts and all(f is not None and len(f) >= 1 for f in fronts.values())
    assert sum(len(f) > 1 for f in fronts.values()) >= 1, "some front must have a trade-off"
    for name, f in fronts.items():
        assert f.objectives == ("mass", "energy")
        F = f.values
        for i in range(len(F)):
            for j in range(len(F)):
                assert not _dominates(F[j], F[i]), (name, i, j)
        assert len({tuple(g) for g in f.genome}) == len(f)
        assert list(F[:, 0]) == sorted(F[:, 0])
        r = reader.structure(name)  # the stored design is the front's lightest point
        assert tuple(f.motor[0]) == r.motor and tuple(f.gear[0]) == r.gear
        assert F[0, 0] == pytest.approx(r.objective, rel=1e-12)


def _reevaluate(task_path, r, trajectory, gravity):
    """(mass, energy, tau) per stored design, rebuilt from the stored kinematics."""
    task = parse_task(yaml.safe_load(Path(task_path).read_text()), Path(task_path))
    cat, payload = task_catalogs(task), _payload(task)
    d = task.drivetrain
    settings = SelectionSettings(objectives=d.objective, material=d.material,
                                 safety_factor=d.safety_factor, stress=d.stress)
    chain, rho = chain_of(r)
    stack = regressor_stack(chain, rho, r.q, r.qd, r.qdd, gravity, trajectory["t"],
                            cache=False)
    problem = design_problem(stack, cat, payload, settings)
    space = problem.space
    density = cat.tubes.material(d.material).density_kg_m3
    # tube of link i from the forward kinematics at q = 0: origin of frame i to that of frame
    # i + 1 (to the tool for the last link); frame 0 is the base
    frames, t_ee = (np.array(x) for x in build_model(chain).fk(np.zeros(chain.n), rho))
    origins = [frames[:3, 4 * i + 3] for i in range(1, chain.n + 1)] + [t_ee[:3, 3]]
    lengths = [np.linalg.norm(origins[i + 1] - origins[i]) for i in range(chain.n)]
    t = trajectory["t"]
    w = np.zeros(len(t))
    w[:-1] += np.diff(t) / 2
    w[1:] += np.diff(t) / 2
    out = []
    f = r.pareto
    for k in range(len(f)):
        x = f.genome[k]
        motors = [cat.motors[x[2 * j]] for j in range(chain.n)]
        trans = [(cat.gears if jt.type.value == "R" else cat.linear_drives)[x[2 * j + 1]]
                 for j, jt in enumerate(chain.joints)]
        assert [m.name for m in motors] == list(f.motor[k])
        assert [g.name for g in trans] == list(f.gear[k])
        mass = sum(m.mass_kg for m in motors) + sum(g.mass_kg for g in trans)
        for i in range(chain.n):
            od, wall = f.tube_outer_diameter_m[k, i], f.tube_wall_m[k, i]
            if np.isnan(od):
                assert lengths[i] <= 1e-3
                continue
            big, small = od / 2, od / 2 - wall
            mass += density * np.pi * (big**2 - small**2) * lengths[i]
        drives = space.drive_properties(x[None])
        delta = space.delta(x[None])[:, 0]
        tau = stack.torques(delta) + r.qdd * drives["j_reflected"][:, 0]
        power = np.maximum(tau * r.qd, 0)                   # motoring only
        energy = float(((power * w[:, None]).sum(axis=0) / drives["eta"][:, 0]).sum())
        assert problem.evaluate(x[None]).feasible[0]
        out.append((mass, energy, tau))
    return out


def test_each_stored_point_equals_a_reevaluation(multi):
    task, path = multi
    reader = ResultsReader(path)
    for name in _fronts(reader):
        r = reader.structure(name)
        again = _reevaluate(task, r, reader.trajectory, reader.gravity)
        for k, (mass, energy, tau) in enumerate(again):
            np.testing.assert_allclose(r.pareto.values[k], [mass, energy], rtol=1e-9)
        np.testing.assert_allclose(again[0][2], r.tau, atol=1e-9 * np.abs(r.tau).max())


def _union(fronts):
    return [(n, k, tuple(f.values[k])) for n, f in fronts.items() for k in range(len(f))]


def test_global_front_is_the_nondominated_subset_of_the_union(multi):
    reader = ResultsReader(multi[1])
    union = _union(_fronts(reader))
    expect = {(n, k) for n, k, a in union if not any(_dominates(b, a) for _, _, b in union)}
    g = reader.global_front()
    assert g.objectives == ("mass", "energy")
    assert set(zip(g.structure, map(int, g.index))) == expect
    assert len(g) == len(expect)
    fronts = _fronts(reader)
    for s, k, v in zip(g.structure, g.index, g.values):
        np.testing.assert_array_equal(v, fronts[s].values[k])


def test_global_front_after_resume(multi, tmp_path):
    """Two structures written, the run stopped; a resumed writer adds the third: the global
    front is recomputed over all three, resumed ones included."""
    reader = ResultsReader(multi[1])
    with h5py.File(multi[1], "r") as f:
        header = RunHeader(int(f.attrs["seed"]), reader.task_text, f.attrs["task_sha256"],
                           reader.trajectory, reader.gravity, tuple(NAMES.split(",")))
    results = [reader.structure(n) for n in NAMES.split(",")]
    out = tmp_path / "resumed.h5"
    first = ResultsWriter(out, header)
    for r in results[:2]:
        first.add(r)                       # shards only: no finalize, as after a kill
    second = ResultsWriter(out, header, resume=True)
    assert second.done() == {r.name for r in results[:2]}
    second.add(results[2])
    second.finalize()
    g, ref = ResultsReader(out).global_front(), reader.global_front()
    assert g.structure == ref.structure
    np.testing.assert_array_equal(g.index, ref.index)
    np.testing.assert_array_equal(g.values, ref.values)


def test_show_and_plot_the_fronts(multi, capsys, tmp_path):
    path = multi[1]
    reader = ResultsReader(path)
    name = next(n for n, f in _fronts(reader).items() if len(f) > 1)
    assert main(["show", str(path), "--structure", name, "--pareto", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    f = reader.structure(name).pareto
    assert len(rows) == len(f)
    assert [r["objectives"]["energy"] for r in rows] == list(f.values[:, 1])
    assert main(["show", str(path), "--structure", name, "--pareto"]) == 0
    text = capsys.readouterr().out
    assert "mass (kg)" in text and "energy (J)" in text
    assert sum(line.lstrip().split(" ")[0].isdigit() for line in text.splitlines()) == len(f)
    assert main(["show", str(path), "--pareto", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    g = reader.global_front()
    assert [r["structure"] for r in rows] == list(g.structure)
    assert main(["show", str(path), "--pareto"]) == 0
    assert g.structure[0] in capsys.readouterr().out
    assert main(["plot", str(path), "-o", str(tmp_path / "plots")]) == 0
    assert (tmp_path / "plots" / "pareto.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_single_objective_run_stores_no_front(tmp_path, capsys):
    task = _task_file(tmp_path, "mass")
    out = tmp_path / "m.h5"
    assert main(["run", str(task), "-o", str(out), "--structures", "S3RRR1", "--no-progress",
                 "--workers", "1", "--cache", str(tmp_path / "cache")]) == 0
    with h5py.File(out, "r") as f:
        names = []
        f.visit(names.append)
    assert not any("pareto" in n for n in names)
    assert ResultsReader(out).global_front() is None
    capsys.readouterr()
    assert main(["show", str(out), "--pareto"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("synth: error:") and "Pareto" in err[0]


def test_a_changed_front_fails_the_checksum(multi, tmp_path):
    import shutil

    from synth_cli.errors import CacheError

    path = tmp_path / "copy.h5"
    shutil.copy(multi[1], path)
    name = ResultsReader(path).names[0]
    with h5py.File(path, "r+") as f:
        f[f"structures/{name}/pareto/objectives"][0, 1] += 1.0
    with pytest.raises(CacheError, match="checksum"):
        ResultsReader(path).structure(name)
