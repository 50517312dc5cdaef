"""`synth structures DOF`: every serial structure for a task (loop 1)."""

from __future__ import annotations

import json

import click


@click.command()
@click.argument("dof", metavar="DOF")
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default="table",
              show_default=True, help="Output format.")
@click.option("--merge-base-twins", is_flag=True,
              help="Drop the twin of a chain whose first prismatic joint lies along base y.")
@click.option("--include-rank-deficient", is_flag=True,
              help="Also list chains of full translational and rotational rank taken "
                   "separately but not jointly.")
def structures(dof: str, fmt: str, merge_base_twins: bool, include_rank_deficient: bool):
    """List the structures for DOF (2T1R, 3T1R or 3T3R)."""
    from ..dof import TaskDoF
    from ..structures import enumerate_structures
    from ..structures.render import table_lines

    task = TaskDoF.parse(dof, "DOF")
    found = enumerate_structures(task, merge_base_twins=merge_base_twins,
                                 include_rank_deficient=include_rank_deficient)
    if fmt == "json":
        click.echo(json.dumps([s.to_json() for s in found], indent=1))
        return
    for line in table_lines(found):
        click.echo(line)
