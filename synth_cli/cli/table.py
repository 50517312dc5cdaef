"""`synth table`: the paper's Table 1 for the three reference robots."""

from __future__ import annotations

import json

import click


@click.command()
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default="table",
              show_default=True, help="Output format.")
def table(fmt: str):
    """Compute Table 1 of the paper (rows A-I) for scara, industrial and lwr."""
    from ..table import PAPER, table as compute

    rows = compute()
    if fmt == "json":
        click.echo(json.dumps({r.robot: {**r.as_dict(), "paper": PAPER[r.robot]} for r in rows},
                              indent=2))
        return
    head = f"{'row':<4}{'quantity':<44}" + "".join(f"{r.robot:>26}" for r in rows)
    lines = [head, "-" * len(head)]

    def line(tag, label, ours, paper):
        cells = "".join(f"{f'{o} ({p})':>26}" for o, p in zip(ours, paper))
        lines.append(f"{tag:<4}{label:<44}{cells}")

    def both(key, fmt_=str):
        return [fmt_(getattr(r, key)) for r in rows], [fmt_(PAPER[r.robot][key]) for r in rows]

    frac = lambda z: f"{z[0]}/{z[1]}={z[0] / z[1]:.0%}"  # noqa: E731
    line("A", "dim q: joint DoF", *both("dof"))
    line("B", "dim rho: kinematic parameters", *both("n_rho"))
    line("C", "dim delta: inertial parameters", *both("n_delta"))
    line("D", "dim beta: base inertial parameters", *both("n_beta"))
    line("E", "zeros in the n x dim beta regressor", *both("zeros", frac))
    line("F", "operations: base regressor", *both("ops_regressor"))
    line("G", "operations: dynamics in base parameters", *both("ops_dynamics"))
    line("H", "operations: regressor x parameters", *both("ops_product"))
    line("I", "decrease using the regressor product", *both("decrease", lambda x: f"{x:.0%}"))
    lines.append("")
    lines.append("ours (paper). Operation counts: arithmetic CasADi SX instructions, gravity an "
                 "input; the paper's are Maple's (additions, multiplications, assignments).")
    click.echo("\n".join(lines))
