"""`synth plot RESULTS -o DIR`: PNG figures for a designer."""

from __future__ import annotations

import click

from .options import results_argument


@click.command()
@results_argument
@click.option("-o", "--output", "out_dir", type=click.Path(file_okay=False), default="plots",
              show_default=True, help="Folder for the PNG files.")
@click.option("--structure", "names", multiple=True,
              help="Structures to plot in detail (default: the best one).")
def plot(results, out_dir, names):
    """Plot the ranking and, for the best (or the named) structures, torques, speeds,
    operating points and the robot with its bodies to scale in its work cell."""
    from ..plots import plot_results

    for path in plot_results(results, out_dir, list(names) or None):
        click.echo(str(path))
