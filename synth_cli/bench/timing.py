"""Wall-clock measurement: repeats interleaved across the methods, after a warm-up.

Every repeat runs all methods, the order rotated, so drift of a shared, noisy machine hits every
method alike. Two protocols for the cache state a timed call starts from:
`WARM` (default): each timed call directly follows an untimed call of the same method, as in
loop 3, which repeats one method on its own data (the paper's timing loops do the same);
`COLD`: each timed call follows another method's call, whose buffers fill the caches.
`SEQUENTIAL` is not interleaved: each method's repeats run back to back (like timing loops in
the paper's Matlab study); fastest for the short BLAS-bound calls on this virtual machine (a
1 ms product following 14 ms of other work, or of sleep, takes about 30 % longer than one
following itself), but drift of the shared machine then hits methods unequally.
"""

from __future__ import annotations

import enum
import gc
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np


class Protocol(enum.Enum):
    WARM = "warm"
    COLD = "cold"
    SEQUENTIAL = "sequential"


@dataclass(frozen=True)
class Stats:
    median_s: float
    min_s: float
    max_s: float
    repeats: int

    @classmethod
    def of(cls, seconds) -> Stats:
        a = np.asarray(seconds, dtype=float)
        return cls(float(np.median(a)), float(a.min()), float(a.max()), int(a.size))


def measure(runs: Mapping[str, Callable[[], None]], repeats: int,
            protocol: Protocol = Protocol.WARM, rotate: int = 0) -> dict[str, Stats]:
    """Median, min and max seconds of every callable over `repeats` timed calls; `rotate`
    shifts the method order (pass the point index)."""
    names = list(runs)
    names = names[rotate % len(names):] + names[:rotate % len(names)]
    order = [(name, False) for name in names]  # warm-up: page faults of fresh buffers
    if protocol is Protocol.SEQUENTIAL:
        order = [(name, timed) for name in names for timed in [False] + [True] * repeats]
    for r in range(repeats if protocol is not Protocol.SEQUENTIAL else 0):
        for i in range(len(names)):
            name = names[(i + r) % len(names)]
            if protocol is Protocol.WARM:
                order.append((name, False))
            order.append((name, True))
    times: dict[str, list[float]] = {name: [] for name in names}
    enabled = gc.isenabled()
    gc.disable()
    try:
        clock = time.perf_counter
        for name, timed in order:
            fn = runs[name]
            t0 = clock()
            fn()
            if timed:
                times[name].append(clock() - t0)
    finally:
        if enabled:
            gc.enable()
    return {name: Stats.of(times[name]) for name in runs}


def linear_fit(ks, seconds) -> tuple[float, float]:
    """(fixed_s, per_delta_s) of the least-squares line seconds = fixed + per_delta * k."""
    ks, seconds = np.asarray(ks, dtype=float), np.asarray(seconds, dtype=float)
    if ks.size < 2:
        return 0.0, float(seconds[0] / ks[0])
    a = np.column_stack([np.ones_like(ks), ks])
    # weight by 1/t so the small-k points (where the fixed part shows) count as much as k = 500
    w = 1.0 / seconds
    coef, *_ = np.linalg.lstsq(a * w[:, None], seconds * w, rcond=None)
    return float(coef[0]), float(coef[1])
