"""Pareto dominance, written once: loop 3's fronts and the results file's fronts use it."""

from __future__ import annotations

import numpy as np

# unit of each objective as stored (objectives are named by the task's `objective` words)
OBJECTIVE_UNITS = {"mass": "kg", "energy": "J", "deflection": "m"}


def unit(name: str) -> str:
    return OBJECTIVE_UNITS.get(name, "")


def nondominated(F) -> np.ndarray:
    """Mask of the rows of F (P x k, minimized) that no other row dominates (<= in every
    objective and < in one). Equal rows do not dominate each other: both are kept."""
    F = np.asarray(F, dtype=float)
    if F.ndim == 2 and F.shape[1] == 1 and len(F):
        # one objective: a row is dominated exactly when another is smaller (NaN rows
        # neither dominate nor are dominated); the loop's mask without the loop
        f = F[:, 0]
        real = f[~np.isnan(f)]
        return ~(f > real.min()) if real.size else np.ones(len(F), dtype=bool)
    keep = np.ones(len(F), dtype=bool)
    for i in range(len(F)):
        dominated = np.all(F <= F[i], axis=1) & np.any(F < F[i], axis=1)
        keep[i] = not dominated.any()
    return keep


def front_order(F, tie=None) -> np.ndarray:
    """Order of the rows of F by the first objective, then the next ones (then `tie`)."""
    F = np.asarray(F, dtype=float)
    keys = [F[:, k] for k in range(F.shape[1] - 1, -1, -1)]
    if tie is not None:
        keys.insert(0, np.asarray(tie))
    return np.lexsort(keys) if len(F) else np.zeros(0, dtype=np.int64)
