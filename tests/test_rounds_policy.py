"""The pipeline's rounds stop after a round that ended worse than the best design so far
(pipeline/job.py STOP_AFTER_WORSE_ROUND): the next round would warm-start from the same best
design again."""

from __future__ import annotations

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent


def _spied_rounds(monkeypatch, name):
    """run_structure on the planar example; per loop-2 call the best loop-3 score and the
    selection of its round."""
    import synth_cli.kinematics as kinematics
    import synth_cli.selection as selection
    from synth_cli.pipeline import job
    from synth_cli.pipeline.run import JobSpec

    rounds = []
    real_synthesize, real_select = kinematics.synthesize, selection.select_drivetrain

    def spy_synthesize(*a, **k):
        rounds.append([])
        return real_synthesize(*a, **k)

    def spy_select(*a, **k):
        design = real_select(*a, **k)
        if design.feasible:
            b = design.best
            rounds[-1].append((job._score(design), (b.motors, b.transmissions, b.tubes)))
        return design

    monkeypatch.setattr(kinematics, "synthesize", spy_synthesize)
    monkeypatch.setattr(selection, "select_drivetrain", spy_select)
    path = ROOT / "tasks" / "planar_pick_place.yaml"
    raw = yaml.safe_load(path.read_text())
    result = job.run_structure(JobSpec(yaml.safe_dump(raw), str(path), name, raw["seed"], None))
    return result, [min(r) for r in rounds]


def test_no_round_after_a_worse_round(monkeypatch):
    """S3PPR1 of the planar example: round 2 (a new selection) ends worse than round 1, so
    there is no round 3 (without the rule: 3 rounds, the same answer, docs/performance.md)."""
    from synth_cli.pipeline import job
    from synth_cli.results import Status

    assert job.STOP_AFTER_WORSE_ROUND and job.MAX_ROUNDS == 3
    result, best = _spied_rounds(monkeypatch, "S3PPR1")
    assert result.status is Status.OK, result.message
    assert len(best) == 2, best
    (score1, selection1), (score2, selection2) = best
    assert score2 > score1 and selection2 != selection1  # worse, and the selection changed
    assert result.objective == score1 and result.objectives["rounds"] == 2.0
