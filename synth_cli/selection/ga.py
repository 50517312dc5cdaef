"""A small integer genetic algorithm for one objective with constraints.

(mu + lambda) survival with feasibility-first ranking (feasible designs by objective, then
infeasible ones by summed violation), binary tournaments, uniform crossover, per-gene mutation
(random reset or a step of one index, so neighbouring catalog parts are explored), and
re-mutation of offspring that duplicate a design already seen in the population. Stops after
`generations` or when the best design has not improved for `stall_generations`. Progress goes
to an optional callback; randomness comes only from the generator passed in.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class GAProgress:
    generation: int
    n_evaluations: int
    best_objective: float      # inf while nothing is feasible
    best_violation: float


@dataclass(frozen=True, eq=False)
class GAResult:
    X: np.ndarray              # final population, ranked best first
    f: np.ndarray
    cv: np.ndarray
    generations: int
    n_evaluations: int
    history: tuple[GAProgress, ...]


def _rank(f, cv):
    return np.lexsort((f, cv))


def _keys(X) -> list[bytes]:
    """Each row's bytes (as `row.tobytes()`), the rows seen as one opaque item each."""
    X = np.ascontiguousarray(X, dtype=np.int64)
    return X.view(np.dtype((np.void, 8 * X.shape[1]))).ravel().tolist()


_STEPS = np.array([-1, 1])


def _mutate(X, upper, rate, rng):
    hit = rng.random(X.shape) < rate
    step = rng.random(X.shape) < 0.5
    reset = rng.integers(0, upper, size=X.shape)
    # rng.choice(_STEPS, size) draws exactly these integers (the same stream)
    walk = np.minimum(np.maximum(X + _STEPS[rng.integers(0, 2, size=X.shape)], 0), upper - 1)
    return np.where(hit, np.where(step, walk, reset), X)


def _offspring_numpy(X, upper, rate, crossover_rate, rng):
    """One generation's kids of the ranked population X: binary tournaments (the lower index
    wins), mates by a permutation, uniform crossover, `_mutate`."""
    population = X.shape[0]
    a, b = rng.integers(0, population, size=(2, population))
    parents = X[np.minimum(a, b)]                   # ranked population: lower index wins
    mates = parents[rng.permutation(population)]
    cross = (rng.random(population) < crossover_rate)[:, None] & \
        (rng.random(X.shape) < 0.5)
    return _mutate(np.where(cross, mates, parents), upper, rate, rng)


def _duplicates_numpy(seen, kids):
    """Which kids are in `seen` (the population's `_keys`) or equal an earlier kid."""
    batch = set()
    # in the population or an earlier kid (a kid in the population need not join the
    # batch: its later copies are in the population too)
    return np.array([k in seen or k in batch or batch.add(k) for k in _keys(kids)],
                    dtype=bool)


def _remutate_numpy(kids, dup, upper, rate, rng):
    """The duplicate kids (mask dup) mutated again, then one forced gene each reset."""
    n_genes = upper.size
    kids[dup] = _mutate(kids[dup], upper, rate, rng)
    forced = rng.integers(0, n_genes, size=int(dup.sum()))
    rows = np.flatnonzero(dup)
    kids[rows, forced] = rng.integers(0, upper[forced])


def run_ga(evaluate: Callable, upper, rng: np.random.Generator, *, population: int = 100,
           generations: int = 100, stall_generations: int = 25, crossover_rate: float = 0.9,
           mutation_rate: float | None = None, initial=None,
           callback: Callable[[GAProgress], None] | None = None,
           compiled: bool = True) -> GAResult:
    """evaluate(X) -> (f (P,), cv (P,)), X integer (P, n_genes) with 0 <= X < upper.
    compiled: the draws and offspring in C where available (`gadraws`: the same numbers)."""
    from .gadraws import Draws

    upper = np.asarray(upper, dtype=np.int64)
    draws = Draws.available(rng, upper) if compiled else None
    free = upper > 1
    n_genes = upper.size
    rate = mutation_rate if mutation_rate is not None else 1.0 / max(1, int(free.sum()))
    X = rng.integers(0, upper, size=(population, n_genes))
    if initial is not None:
        init = np.atleast_2d(np.asarray(initial, dtype=np.int64))[:population]
        X[:len(init)] = init
    f, cv = evaluate(X)
    n_eval = population
    order = _rank(f, cv)
    X, f, cv = X[order], f[order], cv[order]
    history, best, stall, gen = [], (cv[0], f[0]), 0, 0
    for gen in range(1, generations + 1):
        if draws is not None:                           # the same draws, compiled
            kids = draws.offspring(X, rate, crossover_rate)
            draws.dedupe(X, kids, max(rate, 1.0 / n_genes))
        else:
            kids = _offspring_numpy(X, upper, rate, crossover_rate, rng)
            seen = set(_keys(X))
            for _ in range(5):                          # re-mutate duplicates
                dup = _duplicates_numpy(seen, kids)
                if not dup.any():
                    break
                _remutate_numpy(kids, dup, upper, max(rate, 1.0 / n_genes), rng)
        fk, cvk = evaluate(kids)
        n_eval += population
        X = np.vstack([X, kids])
        f, cv = np.concatenate([f, fk]), np.concatenate([cv, cvk])
        order = _rank(f, cv)[:population]
        X, f, cv = X[order], f[order], cv[order]
        now = (cv[0], f[0])
        stall = 0 if now < best else stall + 1
        best = min(best, now)
        progress = GAProgress(gen, n_eval, float(f[0]) if cv[0] == 0 else float("inf"),
                              float(cv[0]))
        history.append(progress)
        if callback is not None:
            callback(progress)
        if stall >= stall_generations:
            break
    return GAResult(X, f, cv, gen, n_eval, tuple(history))
