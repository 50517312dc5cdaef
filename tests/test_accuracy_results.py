"""`synth run` with `accuracy:` end to end: the accuracy group per structure, `synth show
--structure` (table and JSON) and `synth plot`; the stored design meets the limit."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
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
    assert r.objectives["deflection_m"] == rep.max_deviation_m
    assert np.all(rep.deviation_m <= rep.gear_m + rep.link_m + 1e-15)
    assert rep.tool_stiffness_n_m > 0 and rep.natural_frequency_hz.shape == (3,)
    assert 0 <= rep.backlash_share < 1 and rep.encoder_error_m > 0
    capsys.readouterr()
    assert main(["show", str(out), "--structure", "S3RRR1"]) == 0
    text = capsys.readouterr().out
    assert "accuracy: max deviation" in text and "N/mm" in text and "encoder error" in text
    assert main(["show", str(out), "--structure", "S3RRR1", "--format", "json"]) == 0
    detail = json.loads(capsys.readouterr().out)
    assert detail["accuracy"]["max_deviation_m"] == rep.max_deviation_m
    assert main(["plot", str(out), "-o", str(tmp_path / "plots")]) == 0
    assert (tmp_path / "plots" / "S3RRR1_accuracy.png").is_file()
