"""`synth run` with `accuracy:` end to end: the accuracy group per structure, `synth show
--structure` (table and JSON) and `synth plot`; the stored design meets the limit."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from synth_cli.cli.main import main
from synth_cli.results import ResultsReader

TASK = Path(__file__).parent / "resources" / "tiny_2t1r.yaml"
LIMIT = 5e-3


def test_accuracy_results_show_and_plot(tmp_path, capsys):
    doc = yaml.safe_load(TASK.read_text())
    doc["accuracy"] = {"max_deviation_m": LIMIT, "encoder_revolute_rad": 5e-5}
    task = tmp_path / "task.yaml"
    task.write_text(yaml.safe_dump(doc))
    out = tmp_path / "r.h5"
    assert main(["run", str(task), "-o", str(out), "--structures", "S3RRR1", "--workers", "1",
                 "--no-progress", "--cache", str(tmp_path / "cache")]) == 0
    r = ResultsReader(out).structure("S3RRR1")
    rep = r.accuracy
    n_t = r.q.shape[0]
    for name in ("deviation_m", "gear_m", "link_m", "payload_m"):
        assert getattr(rep, name).shape == (n_t,)
    assert rep.max_deviation_m <= LIMIT
    assert r.objectives["deflection_m"] == pytest.approx(rep.max_deviation_m, rel=1e-12)
    assert np.all(rep.deviation_m <= rep.gear_m + rep.link_m + 1e-15)
    assert rep.tool_stiffness_n_m > 0 and rep.natural_frequency_hz.shape == (3,)
    assert 0 <= rep.backlash_share < 1 and rep.encoder_error_m > 0
    capsys.readouterr()
    assert main(["show", str(out), "--structure", "S3RRR1"]) == 0
    text = capsys.readouterr().out
    assert "accuracy: max deviation" in text and "N/mm" in text and "encoder error" in text
    assert main(["show", str(out), "--structure", "S3RRR1", "--format", "json"]) == 0
    detail = json.loads(capsys.readouterr().out)
    assert detail["accuracy"]["max_deviation_m"] == pytest.approx(rep.max_deviation_m)
    assert main(["plot", str(out), "-o", str(tmp_path / "plots")]) == 0
    assert (tmp_path / "plots" / "S3RRR1_accuracy.png").is_file()
    _best_design_against_pinocchio(r, doc)


def _best_design_against_pinocchio(r, doc):
    """The example task's best design (loop 3 on the stored kinematics, the task's settings)
    against the Pinocchio virtual-spring reference, static, at three trajectory samples."""
    pytest.importorskip("pinocchio")
    from stiffness_reference import reference_of
    from synth_cli.catalog import load_catalogs
    from synth_cli.regressors.stack import compute_stack
    from synth_cli.results.robot import chain_of
    from synth_cli.selection import Payload, SelectionSettings, design_problem, select_drivetrain
    from synth_cli.selection.settings import Accuracy

    chain, rho = chain_of(r)
    gravity = np.asarray(doc["gravity_m_s2"], dtype=float)
    pl = doc["payload"]
    payload = Payload(pl["mass_kg"], tuple(pl["com_m"]), tuple(pl["inertia_kgm2"]))
    settings = SelectionSettings(population=16, generations=12, stall_generations=6,
                                 accuracy=Accuracy(max_deviation_m=LIMIT))
    cat = load_catalogs()
    stack = compute_stack(chain, rho, r.q, r.qd, r.qdd, gravity)
    best = select_drivetrain(stack, cat, payload, np.random.default_rng(0), settings).best
    q = r.q[[0, r.q.shape[0] // 2, -1]]
    z = np.zeros_like(q)
    static = design_problem(compute_stack(chain, rho, q, z, z, gravity), cat, payload, settings)
    X = np.array([best.genome])
    tubes = static.space.tube_properties(X)
    c = np.vstack([static.space.quantities(X), np.ones((1, 1))])
    ours = static.evaluate.accuracy.deflection(X, c, tubes, payload=False).total[:, :, 0]
    for t in range(3):
        ref = reference_of(static, chain, rho, best.genome, q[t], gravity)
        print(f"example best design, sample {t}: |ref| {np.linalg.norm(ref) * 1e3:.4f} mm, "
              f"error {np.linalg.norm(ours[t] - ref) / np.linalg.norm(ref):.3%}")
        assert np.linalg.norm(ours[t] - ref) <= 0.02 * np.linalg.norm(ref), (ours[t], ref)
