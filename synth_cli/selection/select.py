"""Loop 3 entry point: choose motors, gears / linear drives and link tubes for one candidate.

    stack = regressor_stack(chain, rho, q, qd, qdd, gravity, t)        # once per kinematics
    result = select_drivetrain(stack, load_catalogs(), Payload(3.0), rng, SelectionSettings())
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..chain import JointType
from ..pareto import nondominated
from .clearance import radius_limits
from .evaluate import Evaluation, PopulationEvaluator
from .exhaustive import exhaustive_search
from .ga import run_ga
from .geometry import link_geometry
from .nsga import run_nsga2
from .settings import Objective, Payload, SelectionSettings
from .space import DesignSpace, design_space


@dataclass(frozen=True)
class Design:
    genome: tuple[int, ...]
    motors: tuple[str, ...]
    transmissions: tuple[str, ...]                   # gear or linear drive per joint
    tubes: tuple[tuple[int, float, float], ...]      # (link, outer diameter m, wall m)
    mass_kg: float
    energy_j: float | None
    feasible: bool
    violation: float
    constraints: tuple[tuple[str, float], ...]       # value / limit - 1 (<= 0 holds)
    deflection_m: float | None = None                # worst tool-point deviation (accuracy)


@dataclass(frozen=True)
class DesignResult:
    best: Design | None                  # lowest first objective among feasible designs
    pareto: tuple[Design, ...]           # feasible non-dominated designs (one objective: ties)
    closest: Design                      # least violating design (== best when feasible)
    objectives: tuple[Objective, ...]
    n_evaluations: int
    generations: int
    wall_s: float
    history: tuple = ()
    population: np.ndarray | None = None  # the GA's final population, ranked (a warm start)
    # the float64 problem the designs were reported with (`design_problem` with the settings)
    problem: "DesignProblem | None" = field(default=None, compare=False, repr=False)

    @property
    def feasible(self) -> bool:
        return self.best is not None


@dataclass(frozen=True, eq=False)
class DesignProblem:
    space: DesignSpace
    evaluate: PopulationEvaluator
    settings: SelectionSettings

    def objective_and_violation(self, X):
        e = self.evaluate(X)
        # e.objectives(...)[:, 0] without stacking: the same values
        return e.objective(self.settings.objectives[0]), e.cv

    def describe(self, X, evaluation: Evaluation | None = None) -> list[Design]:
        X = np.atleast_2d(np.asarray(X, dtype=np.int64))
        e = evaluation or self.evaluate(X)
        sp, cat = self.space, self.space.catalogs
        # the evaluation's arrays as Python values once (feasible and cv are computed on
        # every access)
        mass, feasible, cv, G = (e.mass_kg.tolist(), e.feasible.tolist(), e.cv.tolist(),
                                 e.G.tolist())
        energy = None if e.energy_j is None else e.energy_j.tolist()
        deflection = None if e.deflection_m is None else e.deflection_m.tolist()
        out = []
        for k, x in enumerate(X.tolist()):
            trans = [(cat.gears if t is JointType.R else cat.linear_drives)[x[2 * j + 1]].name
                     for j, t in enumerate(sp.types)]
            tubes = [(i + 1, cat.tubes.outer_diameters_m[x[2 * sp.n + 2 * m]],
                      cat.tubes.wall_thicknesses_m[x[2 * sp.n + 2 * m + 1]])
                     for m, i in enumerate(sp.tube_links)]
            out.append(Design(tuple(x), tuple(cat.motors[x[2 * j]].name for j in range(sp.n)),
                              tuple(trans), tuple(tubes), mass[k],
                              None if energy is None else energy[k], feasible[k], cv[k],
                              tuple(zip(e.names, G[k])),
                              None if deflection is None else deflection[k]))
        return out


def design_problem(stack, catalogs, payload=None, settings: SelectionSettings | None = None,
                   extra_delta=None, budgets=None, radii=None, memo=False) -> DesignProblem:
    """The design space and population evaluator of one candidate; `budgets` (the
    candidate's `bodies.radius_budgets`, with the nominal `radii` by body name) add the
    clearance rows of selection/clearance.py (tubes and, with drive bodies, housings);
    memo: the evaluator remembers its compiled passes' results (`PopulationEvaluator`)."""
    settings = settings or SelectionSettings()
    payload = _payload(payload)
    geometry = link_geometry(stack.chain, stack.rho)
    space = design_space(stack.chain, geometry, catalogs, payload, settings.material,
                         extra_delta)
    limits = radius_limits(budgets, radii, space.tube_links, space.n,
                           [space.housing_lengths(j) for j in range(space.n)]) \
        if budgets else None
    return DesignProblem(space, PopulationEvaluator(stack, space, settings, limits, memo=memo),
                         settings)


def _retyped(problem: DesignProblem, stack, dtype: str) -> DesignProblem:
    """The same design problem evaluated in another dtype: the design space, the clearance
    rows and the evaluator's float64 precomputation are shared (they do not depend on the
    dtype), the evaluator's arrays are cast again."""
    settings = replace(problem.settings, dtype=dtype)
    return DesignProblem(problem.space, PopulationEvaluator(
        stack, problem.space, settings, problem.evaluate.radius_limits,
        shared=problem.evaluate), settings)


def _payload(payload) -> Payload:
    if payload is None:
        return Payload()
    if isinstance(payload, Payload):
        return payload
    return Payload(float(payload))


def select_drivetrain(stack, catalogs, payload, rng: np.random.Generator,
                      settings: SelectionSettings | None = None, *, callback=None,
                      extra_delta=None, budgets=None, radii=None,
                      initial=None) -> DesignResult:
    """Run the loop-3 GA for one kinematic candidate (see the module docstring). `initial`:
    genomes the GA's first population starts with (e.g. another GA's `population`)."""
    settings = settings or SelectionSettings()
    start = time.perf_counter()
    # the GA evaluates in settings.ga_dtype; what is reported is evaluated again in float64
    problem = design_problem(stack, catalogs, payload, replace(settings, dtype=settings.ga_dtype),
                             extra_delta, budgets, radii, memo=True)
    check = problem if settings.ga_dtype == "float64" else _retyped(problem, stack, "float64")
    upper = problem.space.upper
    if initial is not None and np.shape(initial)[-1] != np.size(upper):
        initial = None  # another design space: no warm start
    if initial is not None:  # its best designs; the rest of the population stays random
        initial = np.atleast_2d(initial)[:max(1, round(settings.warm_start_share
                                                        * settings.population))]
    res = run_ga(problem.objective_and_violation, upper, rng,
                 population=settings.population, generations=settings.generations,
                 stall_generations=settings.stall_generations,
                 crossover_rate=settings.crossover_rate,
                 mutation_rate=settings.mutation_rate, initial=initial,
                 callback=callback if len(settings.objectives) == 1 else None)
    X, gens, n_eval, history = res.X, res.generations, res.n_evaluations, res.history
    if len(settings.objectives) == 2:
        def evaluate(X):
            e = problem.evaluate(X)
            return e.objectives(settings.objectives), e.G
        X2, _, _, gens2, n_eval2 = run_nsga2(evaluate, upper, rng,
                                             population=settings.population,
                                             generations=settings.generations,
                                             stall_generations=settings.stall_generations,
                                             callback=callback, initial=res.X)
        X, gens, n_eval = np.vstack([X, X2]), gens + gens2, n_eval + n_eval2
    X = np.unique(X, axis=0)
    e = check.evaluate(X)                       # report in float64
    F = e.objectives(settings.objectives)
    designs = check.describe(X, e)
    ok = e.feasible
    if ok.any():
        idx = np.flatnonzero(ok)
        front = idx[nondominated(F[idx])]
        front = front[np.argsort(F[front, 0])]
        pareto = tuple(designs[i] for i in front)
        best = pareto[0]
    else:
        pareto, best = (), None
    closest = best or designs[int(np.argmin(e.cv))]
    return DesignResult(best, pareto, closest, settings.objectives, int(n_eval), int(gens),
                        time.perf_counter() - start, history, res.X, check)


def exhaustive_optimum(problem: DesignProblem, chunk: int = 2000):
    """(best first objective, genome, feasible count, total) by enumerating every design."""
    return exhaustive_search(problem.objective_and_violation, problem.space.upper, chunk)
