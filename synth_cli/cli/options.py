"""Options shared by several commands, defined once."""

from __future__ import annotations

import click

fmt_option = click.option("--format", "fmt", type=click.Choice(["table", "json"]),
                          default="table", show_default=True, help="Output format.")
results_argument = click.argument("results", type=click.Path(dir_okay=False))
