"""`synth animate RESULTS NAME -o robot.gif`: the robot of structure NAME along its path."""

from __future__ import annotations

import click

from ..errors import ConfigError
from .options import results_argument


@click.command()
@results_argument
@click.argument("name")
@click.option("-o", "--output", type=click.Path(dir_okay=False), required=True,
              help="Animation to write: .gif, or .mp4 where ffmpeg is installed.")
@click.option("--frames", "max_frames", type=click.IntRange(min=1), default=100,
              show_default=True, help="At most this many frames (samples evenly spaced).")
@click.option("--fps", type=click.IntRange(min=1), default=20, show_default=True,
              help="Frames per second.")
@click.option("--no-progress", is_flag=True, help="No progress bar.")
def animate(results, name, output, max_frames, fps, no_progress):
    """Animate structure NAME's optimized robot, drawn to scale, following the trajectory."""
    import json

    from ..animation import animate as draw
    from ..animation.render import check_output
    from ..progress import bar_factory
    from ..results import ResultsReader, Status

    check_output(output)
    reader = ResultsReader(results)
    r = reader.structure(name)
    if r.status is not Status.OK:
        raise ConfigError(f"{results}: structure {name} has no design ({r.status.value}: "
                          f"{r.message})")
    dof = json.loads(reader.task_text).get("dof", "3T3R")
    n = draw(r, reader.trajectory, dof, output, max_frames=max_frames, fps=fps,
             progress=bar_factory(not no_progress, desc="frames", unit="frame"), stored=reader)
    click.echo(f"wrote {output} ({n} frames)")
