"""`synth prepare TASK.yaml`: compile loop 2's keypoint functions ahead of a run."""

from __future__ import annotations

import os

import click

from ..errors import ConfigError
from .run import _names


@click.command()
@click.argument("task", type=click.Path(dir_okay=False))
@click.option("--workers", type=int, default=None,
              help="Compiler processes (default: all cores).")
@click.option("--structures", "structure_names", default=None, metavar="NAME,...",
              help="Only these structures.")
def prepare(task, workers, structure_names):
    """Fill the compiled-code cache for every structure of TASK (reused by every run and by
    every task with the same chains: same DoF, base placement pattern and tool offset)."""
    from ..kinematics.prepare import prepare as prepare_all
    from ..pipeline.run import select_structures
    from ..task import load_task

    if workers is not None and workers < 1:
        raise ConfigError(f"--workers: must be at least 1, got {workers}")
    loaded = load_task(task)
    structures = select_structures(loaded, _names(structure_names))
    done = []

    def report(p):
        done.append(p)
        state = f"compiled, {p.compile_cpu_s:.1f} s of gcc" if p.compile_cpu_s else "cached"
        click.echo(f"[{len(done)}/{len(structures)}] {p.name}: {state}")
    results = prepare_all(structures, loaded, workers or os.cpu_count() or 1, report)
    spent = sum(p.compile_cpu_s for p in results)
    click.echo(f"{len(results)} structures prepared, "
               f"{sum(1 for p in results if p.compile_cpu_s)} compiled ({spent:.0f} s of gcc)")
