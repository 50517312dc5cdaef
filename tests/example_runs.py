"""Small, fast runs of the example tasks (tasks/*.yaml) for tests on every ok structure.

The task is the example's own (trajectory, payload, tool offset, bounds, catalogs), with fewer
samples and a smaller solver and GA budget, so that all structures of a task run in seconds.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from synth_cli.cli.main import main

TASKS = Path(__file__).resolve().parent.parent / "tasks"
SMALL = {"n_samples": 60,
         "solver": {"starts": 2, "candidates": 1, "keypoints": 10, "max_iter": 150},
         "drivetrain": {"population": 16, "generations": 8, "stall_generations": 4}}
# the default suite runs these structures of the 3T1R example (the slow tests: all)
SAMPLE_3T1R = "S4RRPR1,S4PRRR1,S4RPRR1,S4RRRP1,S4PPRR1"


def small_task(name: str, directory: Path) -> Path:
    data = yaml.safe_load((TASKS / f"{name}.yaml").read_text())
    data.update(SMALL)
    for key, path in data.get("catalogs", {}).items():
        data["catalogs"][key] = str((TASKS / path).resolve())
    out = directory / f"{name}.yaml"
    out.write_text(yaml.safe_dump(data))
    return out


def run_example(name: str, directory: Path, structures: str | None = None) -> Path:
    """The results file of a small run of tasks/<name>.yaml (structures: NAME,... or all)."""
    directory.mkdir(parents=True, exist_ok=True)
    out = directory / f"{name}.h5"
    args = ["run", str(small_task(name, directory)), "-o", str(out), "--no-progress",
            "--workers", "1", "--cache", str(directory / "cache")]
    if structures:
        args += ["--structures", structures]
    assert main(args) == 0
    return out
