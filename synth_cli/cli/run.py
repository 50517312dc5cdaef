"""`synth run TASK.yaml`: the whole synthesis."""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import ConfigError

EXIT_FAILED = 1  # the run finished, but some structures `failed` (not `infeasible`)
EXIT_WRITE = 74  # the results could not be written, e.g. a full disk (sysexits EX_IOERR)


def _names(value: str | None):
    if not value:
        return None
    names = tuple(n.strip() for n in value.split(",") if n.strip())
    if not names:
        raise ConfigError("--structures: no structure names given")
    return names


@click.command()
@click.argument("task", type=click.Path(dir_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False), default="results.h5",
              show_default=True, help="Results file (HDF5).")
@click.option("--workers", type=int, default=None,
              help="Local worker processes (default: all cores).")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Send the structures to a Dask scheduler, e.g. tcp://host:8786.")
@click.option("--seed", type=int, default=None, help="Seed of every random choice "
              "(default: the task file's seed).")
@click.option("--resume", is_flag=True, help="Complete an interrupted results file.")
@click.option("--overwrite", is_flag=True, help="Replace an existing results file.")
@click.option("--structures", "structure_names", default=None, metavar="NAME,...",
              help="Only these structures.")
@click.option("--cache", type=click.Path(file_okay=False), default=None,
              help="Regressor-stack cache folder (default: the user cache directory).")
@click.option("--no-progress", is_flag=True, help="No progress bars.")
def run(task, output, workers, scheduler, seed, resume, overwrite, structure_names, cache,
        no_progress):
    """Run the combined structural and dimensional synthesis of TASK."""
    from ..pipeline.executor import local_workers, single_thread_env

    if local_workers(workers, scheduler) > 1:  # before numpy loads its BLAS: the forked
        single_thread_env()                    # workers keep this process's one thread
    from ..pipeline.run import Interrupted, RunOptions, WriteFailed, run as run_synthesis
    from ..pipeline.signals import exit_status, stop_on_signals
    from ..progress import bar_factory

    if workers is not None and workers < 1:
        raise ConfigError(f"--workers: must be at least 1, got {workers}")
    if resume and overwrite:
        raise ConfigError("--resume and --overwrite exclude each other")
    options = RunOptions(output=Path(output), workers=workers, scheduler=scheduler, seed=seed,
                         resume=resume, overwrite=overwrite,
                         structures=_names(structure_names),
                         cache=Path(cache) if cache else None, progress=not no_progress)
    with stop_on_signals():  # SIGTERM and SIGHUP stop the run like Ctrl-C
        try:
            summary = run_synthesis(task, options,
                                    progress_factory=bar_factory(not no_progress))
        except Interrupted as exc:
            click.echo(f"synth: {exc}", err=True)
            raise SystemExit(128 + exc.signum) from None
        except WriteFailed as exc:
            click.echo(f"synth: error: {exc}", err=True)
            raise SystemExit(EXIT_WRITE) from None
        try:
            _report(summary)
        except KeyboardInterrupt as exc:
            click.echo(f"synth: interrupted after the run finished; the results in "
                       f"{summary.output} are complete", err=True)
            raise SystemExit(exit_status(exc)) from None
    failed = summary.counts()["failed"]
    if failed:  # after the results and the summary: scripts and cluster jobs notice
        click.echo(f"synth: {failed} of {len(summary.ranking)} structures failed (see their "
                   f"messages in the ranking); exit status {EXIT_FAILED}", err=True)
        raise SystemExit(EXIT_FAILED)


def _report(summary) -> None:
    from .show import ranking_table

    click.echo(ranking_table([(r.name, r.status.value, r.objective, r.message)
                              for r in summary.ranking]))
    counts = summary.counts()
    click.echo(f"\n{len(summary.ranking)} structures: {counts['ok']} ok, "
               f"{counts['infeasible']} infeasible, {counts['failed']} failed; "
               f"{summary.computed} computed, {summary.skipped} already done; "
               f"{summary.wall_s:.1f} s. Results: {summary.output}")
