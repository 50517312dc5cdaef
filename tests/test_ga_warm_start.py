"""GA warm start (drivetrain.warm_start): a GA started from another GA's final population
ends no worse than the best design it was given (elitist survival), only the best share of
it seeds the GA, each later GA of a structure starts from the best design so far (the default
since issue 15), and a warm-started run gives the same results with 1 and 2 workers and with a
cold or a warm cache."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml

from synth_cli.cli.main import main
from test_pipeline import NAMES, TASK, digest


def test_warm_started_ga_is_no_worse_than_its_start():
    from test_selection_ga import case
    from synth_cli.selection import Payload, SelectionSettings, design_problem, select_drivetrain

    stack, catalogs = case.__wrapped__()
    payload = Payload(2.0)
    settings = SelectionSettings(population=24, generations=4, stall_generations=4)
    first = select_drivetrain(stack, catalogs, payload, np.random.default_rng(1), settings)
    assert first.population is not None and first.population.shape[0] == 24
    warm = select_drivetrain(stack, catalogs, payload, np.random.default_rng(2), settings,
                             initial=first.population)
    cold = select_drivetrain(stack, catalogs, payload, np.random.default_rng(2), settings)
    problem = design_problem(stack, catalogs, payload, settings)
    f, cv = problem.objective_and_violation(first.population[:1])
    if cv[0] == 0:
        assert warm.feasible and warm.best.objective <= float(f[0]) * (1 + 1e-6)
    assert not np.array_equal(warm.population, cold.population)


def test_warm_start_seeds_only_the_best_share(monkeypatch):
    """SelectionSettings.warm_start_share: the GA starts from the best designs of the given
    ranked population (10 % by default, at least one); the rest is drawn at random."""
    from test_selection_ga import case
    from synth_cli.selection import Payload, SelectionSettings, select_drivetrain
    import synth_cli.selection.select as select

    stack, catalogs = case.__wrapped__()
    seen = []
    real = select.run_ga
    monkeypatch.setattr(select, "run_ga", lambda *a, initial=None, **k: (
        seen.append(initial), real(*a, initial=initial, **k))[1])
    settings = SelectionSettings(population=24, generations=3, stall_generations=3)
    first = select_drivetrain(stack, catalogs, Payload(2.0), np.random.default_rng(1), settings)
    for share, kept in ((0.1, 2), (0.01, 1), (1.0, 24)):
        select_drivetrain(stack, catalogs, Payload(2.0), np.random.default_rng(2),
                          replace(settings, warm_start_share=share), initial=first.population)
        assert np.array_equal(seen[-1], first.population[:kept])
    assert seen[0] is None


def _task_with_warm_start(tmp_path: Path) -> Path:
    raw = yaml.safe_load(TASK.read_text())
    raw.setdefault("drivetrain", {})["warm_start"] = True
    path = tmp_path / "warm.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


def test_warm_start_runs_are_reproducible(tmp_path):
    task = _task_with_warm_start(tmp_path)

    def run(out, *extra):
        args = ["run", str(task), "-o", str(tmp_path / out), "--structures", NAMES,
                "--no-progress", "--cache", str(tmp_path / "cache"), *extra]
        assert main(args) == 0
        return digest(tmp_path / out)
    one = run("one.h5", "--workers", "1")                 # cold regressor cache
    two = run("two.h5", "--workers", "2")                 # warm cache, two workers
    assert one == two


def test_warm_start_seeds_from_the_best_design_so_far(tmp_path, monkeypatch):
    """Each later GA of a structure starts from the final population of the best feasible
    design found before it (its first objective), not from whichever GA ran last."""
    import synth_cli.selection as selection
    from synth_cli.pipeline.job import _score, run_structure
    from synth_cli.pipeline.run import JobSpec

    real, calls = selection.select_drivetrain, []

    def recording(*args, initial=None, **kwargs):
        design = real(*args, initial=initial, **kwargs)
        calls.append((initial, design))
        return design
    monkeypatch.setattr(selection, "select_drivetrain", recording)
    example = Path(__file__).parents[1] / "tasks" / "planar_pick_place.yaml"  # 3 candidates
    raw = yaml.safe_load(example.read_text())
    raw["catalogs"] = {k: str((example.parent / v).resolve()) for k, v in raw["catalogs"].items()}
    raw.setdefault("drivetrain", {})["warm_start"] = True
    task = tmp_path / "planar_warm.yaml"
    task.write_text(yaml.safe_dump(raw))
    spec = JobSpec(task_text=task.read_text(), task_path=str(task), structure="S3RRR1", seed=1,
                   cache=str(tmp_path / "cache"))
    assert run_structure(spec).status.value == "ok"
    assert calls[0][0] is None and len(calls) >= 3
    best, not_last = None, 0
    for k, (initial, design) in enumerate(calls):
        assert initial is (None if best is None else best.population)
        not_last += best is not None and best is not calls[k - 1][1]
        if design.feasible and (best is None or _score(design) < _score(best)):
            best = design
    assert not_last  # some GA followed one that was not the best so far (the old behaviour)
