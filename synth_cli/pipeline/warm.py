"""A new worker's start-up, before its first job: the modules a structure's job imports and the
task's catalogs (parsed once per process, `catalog/load.py`), while the main process still
validates the task and opens the results file (`synth run` starts its workers first).
Forked workers (`executor.start_method`) inherit it from the main process, which runs it once
before the fork (about 0.15 s CPU); spawned ones run it themselves.

Measured on the planar example (load 6): the imports about 1.0 s and the catalogs 0.33 s of a
spawned worker's first job that overlap with the main process's own start-up.
"""

from __future__ import annotations

import functools
import logging

log = logging.getLogger(__name__)


@functools.lru_cache(maxsize=4)
def job_task(task_text: str, task_path: str):
    """The task of a job, parsed once per process (PyYAML and validation took about 9 ms per
    structure) by the loader `task.load_task` uses (`yamlsafe.parse_yaml`); parse errors are
    raised, never kept. The Task is frozen and its trajectory file (a CSV) is read by
    `build_trajectory` in every job, as before."""
    from pathlib import Path

    from ..errors import ConfigError
    from ..task import parse_task
    from ..yamlsafe import parse_yaml

    path = Path(task_path)  # the loader and bounds of `load_task` (libyaml where PyYAML has it)
    return parse_task(parse_yaml(task_text, path, ConfigError), path)


def warm_up(task_text: str, task_path: str) -> None:
    """Import the job's modules, parse the task and load its catalogs; never raises (a failing
    pool initializer breaks the pool; the main process reports every input error itself)."""
    try:
        from ..kinematics import synthesize  # noqa: F401 - the imports of job._run
        from ..regressors import regressor_stack  # noqa: F401
        from ..selection import select_drivetrain  # noqa: F401
        from ..structures import get_structure  # noqa: F401
        from .bodies import candidate_budgets  # noqa: F401
        from .job import task_catalogs

        task_catalogs(job_task(task_text, task_path))
    except Exception as exc:  # noqa: BLE001 - the job itself reports what is wrong
        log.debug("worker warm-up: %s", exc)
