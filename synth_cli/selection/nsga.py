"""Two objectives (mass, energy): pymoo's NSGA-II on the integer genes, vectorized evaluation.

The run starts from the final population of the single-objective GA on the first objective
(feasible designs are rare: about 0.3 % or fewer of random LWR designs). Integer genes are
handled by SBX and polynomial mutation with rounding (catalogs are sorted by size, so
neighbouring indices are similar parts); genes with a single choice are left out of pymoo's
variable vector. Termination: `generations`, or pymoo's default multi-objective
tolerance check over `stall_generations` (never while the constraint violation still falls).
"""

from __future__ import annotations

from typing import Callable

import numpy as np


def run_nsga2(evaluate: Callable, upper, rng: np.random.Generator, *, population: int,
              generations: int, stall_generations: int, callback=None, initial=None):
    """evaluate(X) -> (F (P, 2), G (P, k)). `initial`: designs to start from (for example the
    final population of the single-objective GA). Returns (X, F, G, generations, evaluations)
    of the final population."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.callback import Callback
    from pymoo.core.problem import Problem
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.repair.rounding import RoundingRepair
    from pymoo.operators.sampling.rnd import IntegerRandomSampling
    from pymoo.optimize import minimize
    from pymoo.termination.default import DefaultMultiObjectiveTermination

    upper = np.asarray(upper, dtype=np.int64)
    free = np.flatnonzero(upper > 1)

    def full(x):
        X = np.zeros((x.shape[0], upper.size), dtype=np.int64)
        X[:, free] = np.clip(np.rint(x), 0, upper[free] - 1).astype(np.int64)
        return X

    probe_f, probe_g = evaluate(np.zeros((1, upper.size), dtype=np.int64))

    class _Problem(Problem):
        def __init__(self):
            super().__init__(n_var=free.size, n_obj=probe_f.shape[1],
                             n_ieq_constr=probe_g.shape[1], xl=np.zeros(free.size),
                             xu=(upper[free] - 1).astype(float), vtype=int)

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"], out["G"] = evaluate(full(x))

    class _Progress(Callback):
        def notify(self, algorithm):
            if callback is None:
                return
            from .ga import GAProgress
            pop = algorithm.pop
            F, cv = pop.get("F"), pop.get("CV").reshape(-1)
            ok = cv <= 0
            callback(GAProgress(int(algorithm.n_gen), int(algorithm.evaluator.n_eval),
                                float(F[ok, 0].min()) if ok.any() else float("inf"),
                                float(cv.min())))

    sampling = IntegerRandomSampling()
    if initial is not None:
        init = np.asarray(initial, dtype=np.int64)[:population, free].astype(float)
        fill = rng.integers(0, upper[free], size=(population - len(init), free.size))
        sampling = np.vstack([init, fill.astype(float)])
    algorithm = NSGA2(pop_size=population, sampling=sampling,
                      crossover=SBX(prob=0.9, eta=3.0, vtype=float, repair=RoundingRepair()),
                      mutation=PM(prob=0.9, eta=3.0, vtype=float, repair=RoundingRepair()),
                      eliminate_duplicates=True)
    termination = DefaultMultiObjectiveTermination(period=stall_generations,
                                                   n_max_gen=generations, cvtol=0.0)
    res = minimize(_Problem(), algorithm, termination, seed=int(rng.integers(2**31 - 1)),
                   callback=_Progress(), verbose=False)
    pop = res.pop
    return full(pop.get("X")), pop.get("F"), pop.get("G"), res.algorithm.n_gen, \
        res.algorithm.evaluator.n_eval
