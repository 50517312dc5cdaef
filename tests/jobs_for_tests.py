"""Picklable jobs for executor tests (importable by spawned worker processes)."""

from __future__ import annotations

import os
import zlib
from pathlib import Path

import numpy as np


def seeded_sum(arg):
    seed, name = arg
    rng = np.random.default_rng(np.random.SeedSequence([seed, zlib.crc32(name.encode())]))
    return float(rng.normal(size=1000).sum())


def die_once(arg):
    """Kills its worker process the first time (marker file), succeeds the second time."""
    marker, name = arg
    marker = Path(marker)
    if name == "victim" and not marker.exists():
        marker.write_text("died")
        os._exit(9)
    return name


def always_die(arg):
    if arg == "victim":
        os._exit(9)
    return arg


def raises(arg):
    if arg == "bad":
        raise RuntimeError("a bug in one job")
    return arg


def note_pid(folder):
    """A warm-up: notes the worker's pid (a file per worker process)."""
    (Path(folder) / f"{os.getpid()}.warm").write_text("")


def slow_exit(folder):
    """A warm-up: the worker's interpreter teardown takes 5 s, then notes the pid."""
    import atexit
    import time

    def teardown():
        time.sleep(5.0)
        (Path(folder) / f"{os.getpid()}.exited").write_text("")

    atexit.register(teardown)


def pid_of_worker(arg):
    return os.getpid()


WARMED: list[int] = []  # the processes that ran `warm_note` (a forked worker inherits it)


def warm_note(folder):
    """A warm-up: notes the process (in WARMED and a file) and imports `import_probe`, which
    notes every process that imports it."""
    import import_probe  # noqa: F401

    WARMED.append(os.getpid())
    (Path(folder) / f"{os.getpid()}.warm").write_text("")


def worker_state(arg):
    """What a job sees of its worker process: parent, warm-ups, imports, signal handling."""
    import signal
    import sys

    names = {signal.SIG_DFL: "SIG_DFL", signal.SIG_IGN: "SIG_IGN",
             signal.default_int_handler: "default_int"}
    stops = {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}
    return {"pid": os.getpid(), "ppid": os.getppid(), "warmed": list(WARMED),
            "probe": "import_probe" in sys.modules,
            "handlers": [names.get(signal.getsignal(s), "python")
                         for s in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT)],
            "blocked": sorted(int(s) for s in signal.pthread_sigmask(signal.SIG_BLOCK, [])
                              & stops)}
