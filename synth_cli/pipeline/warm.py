"""A new worker's start-up, before its first job: the modules a structure's job imports and the
task's catalogs (parsed once per process, `catalog/load.py`), while the main process still
validates the task and opens the results file (`synth run` starts its workers first).

Measured on the planar example (load 6): the imports about 1.0 s and the catalogs 0.33 s of a
worker's first job that now overlap with the main process's own start-up.
"""

from __future__ import annotations

import logging

log = logging.getLogger(__name__)


def warm_up(task_text: str, task_path: str) -> None:
    """Import the job's modules, parse the task and load its catalogs; never raises (a failing
    pool initializer breaks the pool; the main process reports every input error itself)."""
    try:
        from pathlib import Path

        import yaml

        from ..kinematics import synthesize  # noqa: F401 - the imports of job._run
        from ..regressors import regressor_stack  # noqa: F401
        from ..selection import select_drivetrain  # noqa: F401
        from ..structures import get_structure  # noqa: F401
        from ..task import parse_task
        from .bodies import candidate_budgets  # noqa: F401
        from .job import task_catalogs

        task_catalogs(parse_task(yaml.safe_load(task_text), Path(task_path)))
    except Exception as exc:  # noqa: BLE001 - the job itself reports what is wrong
        log.debug("worker warm-up: %s", exc)
