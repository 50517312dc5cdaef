"""`synth export-urdf RESULTS NAME -o robot.urdf`."""

from __future__ import annotations

import click

from ..errors import ConfigError
from .options import results_argument


@click.command("export-urdf")
@results_argument
@click.argument("name")
@click.option("-o", "--output", type=click.Path(dir_okay=False), required=True,
              help="URDF file to write.")
def export_urdf(results, name, output):
    """Write the URDF of structure NAME's optimized robot."""
    from pathlib import Path

    import json

    from ..export.urdf import joint_limits_of, to_urdf
    from ..results import ResultsReader, Status

    reader = ResultsReader(results)
    r = reader.structure(name)
    if r.status is not Status.OK:
        raise ConfigError(f"{results}: structure {name} has no design ({r.status.value}: "
                          f"{r.message})")
    text = to_urdf(r, joint_limits_of(r, json.loads(reader.task_text)), reader)
    out = Path(output)
    if not out.parent.is_dir():
        raise ConfigError(f"{output}: folder {out.parent} does not exist")
    out.write_text(text)
    click.echo(f"wrote {out}")
