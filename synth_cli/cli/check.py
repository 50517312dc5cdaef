"""`synth check TASK.yaml`: validate a task and its catalogs without running anything."""

from __future__ import annotations

import click


@click.command()
@click.argument("task", type=click.Path(dir_okay=False))
@click.option("--structures", "structure_names", default=None, metavar="NAME,...",
              help="Also check that these structures exist and fit the task.")
def check(task, structure_names):
    """Validate TASK and the catalogs it uses; print what a run would do."""
    from ..pipeline.job import task_catalogs
    from ..pipeline.run import select_structures
    from ..task import build_trajectory, load_task
    from ..task.environment import describe
    from ..task.memory import check_memory, parallel_jobs
    from .run import _names

    t = load_task(task)
    cat = task_catalogs(t)
    structures = select_structures(t, _names(structure_names))
    check_memory(t, max(len(s.joints) for s in structures), len(structures),
                 parallel_jobs(None, None, len(structures)))
    traj = build_trajectory(t)
    click.echo(f"{task}: ok\n"
               f"  task {t.name}: {t.dof.value}, {traj.n} samples over {traj.t_s[-1]:.3f} s, "
               f"seed {t.seed}\n"
               f"  {len(structures)} structures, e.g. "
               f"{', '.join(s.name for s in structures[:5])}\n"
               f"  catalogs: {len(cat.motors)} motors, {len(cat.gears)} gears, "
               f"{len(cat.linear_drives)} linear drives, "
               f"{len(cat.tubes.outer_diameters_m) * len(cat.tubes.wall_thicknesses_m)} tube "
               f"sizes")
    click.echo(describe(t))
