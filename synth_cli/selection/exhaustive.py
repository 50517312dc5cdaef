"""Exhaustive enumeration of a small design space (the reference for testing the GA)."""

from __future__ import annotations

import numpy as np


def enumerate_designs(upper, start: int, stop: int) -> np.ndarray:
    """Designs number start..stop-1 of the full product space, as (stop-start, n_genes)."""
    idx = np.arange(start, stop, dtype=np.int64)
    return np.stack(np.unravel_index(idx, tuple(int(u) for u in upper)), axis=1)


def exhaustive_search(evaluate, upper, chunk: int = 2000):
    """evaluate(X) -> (f, cv). Returns (best f, best genome, number of feasible designs,
    total designs); best f is inf and the genome None when nothing is feasible."""
    total = int(np.prod(np.asarray(upper, dtype=np.int64)))
    best_f, best_x, n_feasible = np.inf, None, 0
    for a in range(0, total, chunk):
        X = enumerate_designs(upper, a, min(total, a + chunk))
        f, cv = evaluate(X)
        ok = cv == 0
        n_feasible += int(ok.sum())
        if ok.any():
            k = np.flatnonzero(ok)[np.argmin(f[ok])]
            if f[k] < best_f:
                best_f, best_x = float(f[k]), X[k].copy()
    return best_f, best_x, n_feasible, total
