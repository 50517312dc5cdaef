"""Will a run fit in memory? Checked before anything starts, from the number of samples N_T.

What grows with N_T in one structure's job, in float64 numbers per sample for n joints:
the internal-wrench regressor stack (6n x 10n), the full and the base-parameter regressor
stacks (n x 10n each, at most), and loop 3's torque block (n rows per design, 128 designs per
block). That is a lower bound: a job's peak resident memory (`/usr/bin/time -f %M`, one
structure, --workers 1, N_T = 200 -> 4000 resp. 500 -> 4000) grows by about 18 kB per sample
for the 2T1R test task's S3RRR1 (n = 3; bound 8.8 kB) and 72 kB for S6PPPRRR1 of the 3T3R
example (n = 6; bound 29 kB), 2.0 to 2.5 times the bound, from temporaries of the inverse
kinematics, the compiled evaluations and the GA. The main process keeps, per
structure, q, qd, qdd and tau (4 n numbers per sample) until the results file is written.

A run is refused only when this lower bound does not fit into the memory available now
(`MemAvailable`, or the cgroup limit when lower), so a run that might fit is never refused.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import ConfigError

GA_BLOCK = 128  # designs per loop-3 evaluation block (selection settings' default chunk)


def job_bytes_per_sample(n_joints: int) -> int:
    n = int(n_joints)
    return 8 * (60 * n * n + 10 * n * n + 10 * n * n + GA_BLOCK * n)


def main_bytes_per_sample(n_joints: int, n_structures: int) -> int:
    return 8 * (25 + 4 * int(n_joints) * int(n_structures))  # trajectory + kept results


def csv_rows(path: Path) -> int:
    """Data rows of a trajectory CSV (lines after the header), counted without parsing."""
    count, last = 0, b"\n"
    with open(path, "rb") as f:
        while chunk := f.read(1 << 20):
            count += chunk.count(b"\n")
            last = chunk[-1:]
    return max(count - (last == b"\n"), 0)  # the header line; a final line without newline


def n_samples(task) -> int:
    path = getattr(task.trajectory, "path", None)
    if path is not None:
        try:
            return csv_rows(Path(path))
        except OSError:
            return 0  # reported by the CSV reader with its own message
    return int(task.n_samples)


def available_bytes() -> int | None:
    """Memory available to this process now, or None where it cannot be found."""
    avail = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                avail = int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    try:
        limit = Path("/sys/fs/cgroup/memory.max").read_text().strip()
        used = int(Path("/sys/fs/cgroup/memory.current").read_text())
        if limit != "max":
            free = max(int(limit) - used, 0)
            avail = free if avail is None else min(avail, free)
    except (OSError, ValueError):
        pass
    return avail


def _size(b: float) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if b < 1000 or unit == "PB":
            return f"{b:.3g} {unit}"
        b /= 1000


def check_memory(task, n_joints: int, n_structures: int, parallel: int,
                 available: int | None = None) -> None:
    """ConfigError (one line) when the run cannot fit into the available memory.

    n_joints: the most joints of the structures; parallel: structures computed at once on
    this machine (0 with a Dask scheduler: only the main process is here).
    """
    avail = available_bytes() if available is None else available
    if avail is None:
        return
    n = n_samples(task)
    per_job = n * job_bytes_per_sample(n_joints)
    need = parallel * per_job + n * main_bytes_per_sample(n_joints, n_structures)
    if need <= avail:
        return
    key = "trajectory.csv" if getattr(task.trajectory, "path", None) is not None \
        else "n_samples"
    at_once = (f"{parallel} structure{'s' if parallel > 1 else ''} at once, "
               f"{_size(per_job)} each") if parallel else "the results kept in this process"
    raise ConfigError(f"{task.source or task.name}: {key}: {n} samples need at least "
                      f"{_size(need)} of memory ({at_once}); {_size(avail)} is available "
                      f"(fewer samples, or fewer --workers)")


def parallel_jobs(workers: int | None, scheduler: str | None, n_structures: int) -> int:
    if scheduler:
        return 0
    return max(1, min(workers or os.cpu_count() or 1, n_structures))
