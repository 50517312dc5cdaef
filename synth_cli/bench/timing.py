"""Wall-clock measurement: one warm-up call, then repeats interleaved across the methods.

Interleaving (all methods once per repeat, the order rotated) spreads the drift of a shared,
noisy machine over every method alike, so ratios are fairer than back-to-back blocks.
"""

from __future__ import annotations

import gc
import time
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np


@dataclass(frozen=True)
class Stats:
    median_s: float
    min_s: float
    max_s: float
    repeats: int

    @classmethod
    def of(cls, seconds) -> "Stats":
        a = np.asarray(seconds, dtype=float)
        return cls(float(np.median(a)), float(a.min()), float(a.max()), int(a.size))


def measure(runs: Mapping[str, Callable[[], None]], repeats: int) -> dict[str, Stats]:
    """Median, min and max seconds of every callable over `repeats` interleaved calls."""
    names = list(runs)
    for name in names:  # warm-up: page faults of fresh buffers, caches, lazy loading
        runs[name]()
    times: dict[str, list[float]] = {name: [] for name in names}
    enabled = gc.isenabled()
    gc.disable()
    try:
        clock = time.perf_counter
        for r in range(repeats):
            for i in range(len(names)):
                name = names[(i + r) % len(names)]
                fn = runs[name]
                t0 = clock()
                fn()
                times[name].append(clock() - t0)
    finally:
        if enabled:
            gc.enable()
    return {name: Stats.of(times[name]) for name in names}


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
