"""`synth bench`: the paper's Fig. 4, RegMult against InvDyn, for synth's own implementation."""

from __future__ import annotations

import os
import sys

import click

from ..errors import ConfigError


def _ints(option: str, text: str | None) -> tuple[int, ...] | None:
    if text is None:
        return None
    try:
        values = tuple(int(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise ConfigError(f"option {option}: expected comma-separated integers, "
                          f"got {text!r}") from None
    if not values or min(values) < 1:
        raise ConfigError(f"option {option}: expected positive integers, got {text!r}")
    return values


@click.command()
@click.option("--robots", default="scara,industrial,lwr", show_default=True,
              help="Comma-separated reference robots (left panel).")
@click.option("--samples", type=int, default=1000, show_default=True,
              help="Trajectory samples N_T of the left panel.")
@click.option("--iterations", default=None,
              help="Comma-separated numbers k of delta iterations [1,2,5,...,500].")
@click.option("--repeats", type=int, default=None, help="Timed repeats per point [5].")
@click.option("--threads", type=int, default=1, show_default=True,
              help="Threads for every method: compiled loops, BLAS and OpenMP.")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of the trajectories and deltas.")
@click.option("--layout", type=click.Choice(["nonzero", "dense"]), default="nonzero",
              show_default=True, help="Regressor stack: per-joint non-zero columns, or dense.")
@click.option("--protocol", type=click.Choice(["warm", "cold", "sequential"]), default="warm",
              show_default=True, help="Interleaved, each timed call after an untimed call of "
              "the same method (warm) or after another method's call (cold); or each method's "
              "repeats back to back (sequential).")
@click.option("--ratio-robot", default="lwr", show_default=True,
              help="Robot of the right panel ('none' to skip it).")
@click.option("--ratio-samples", default=None,
              help="Comma-separated N_T of the right panel [10,30,...,10000].")
@click.option("--ratio-iterations", default=None,
              help="Comma-separated k of the right panel [10,50,100].")
@click.option("--pinocchio/--no-pinocchio", default=True, show_default=True,
              help="Time Pinocchio's RNEA loop too (when pin is installed).")
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default="table",
              show_default=True, help="Output format.")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None,
              help="Write the two-panel figure (PNG) here.")
@click.option("--quick", is_flag=True,
              help="Fewer points and repeats (under a minute; CI's smoke test).")
def bench(robots, samples, iterations, repeats, threads, seed, layout, protocol, ratio_robot,
          ratio_samples, ratio_iterations, pinocchio, fmt, plot_path, quick):
    """Time invdyn, regmult, regmult_batched and Pinocchio over delta iterations (Fig. 4)."""
    if threads < 1:
        raise ConfigError(f"option --threads: must be at least 1, got {threads}")
    if "numpy" not in sys.modules:  # takes effect only before the BLAS is loaded
        os.environ["OPENBLAS_NUM_THREADS"] = os.environ["OMP_NUM_THREADS"] = str(threads)
    import json

    from ..bench.problem import StackLayout
    from ..bench.report import document, environment, text
    from ..bench.run import QUICK, BenchConfig, run_bench
    from ..bench.threads import set_blas_threads
    from ..bench.timing import Protocol
    from ..robots import REFERENCE_ROBOTS

    names = tuple(r.strip() for r in robots.split(",") if r.strip())
    ratio = None if ratio_robot.lower() == "none" else ratio_robot
    for name in (*names, *([ratio] if ratio else [])):
        if name not in REFERENCE_ROBOTS:
            raise ConfigError(f"option --robots/--ratio-robot: unknown robot {name!r}; "
                              f"choose from {', '.join(REFERENCE_ROBOTS)}")
    given = {"iterations": _ints("--iterations", iterations),
             "ratio_samples": _ints("--ratio-samples", ratio_samples),
             "ratio_iterations": _ints("--ratio-iterations", ratio_iterations),
             "repeats": repeats}
    defaults = QUICK if quick else {}
    options = {k: v if v is not None else defaults.get(k) for k, v in given.items()}
    cfg = BenchConfig(robots=names, samples=samples, threads=threads, seed=seed,
                      layout=StackLayout(layout), protocol=Protocol(protocol),
                      pinocchio=pinocchio, ratio_robot=ratio,
                      **{k: v for k, v in options.items() if v is not None})
    set_blas_threads(threads)
    env = environment(cfg)
    results, sweep = run_bench(cfg)
    doc = document(cfg, results, sweep, env, command=" ".join(["synth", *sys.argv[2:]])
                   if sys.argv and sys.argv[0].endswith("synth") else None)
    if plot_path:
        from ..bench.plot import figure
        figure(doc, plot_path)
    click.echo(json.dumps(doc, indent=2) if fmt == "json" else text(doc))
