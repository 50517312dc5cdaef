"""The two experiments of the paper's Fig. 4, with synth's methods.

Left: total seconds against the number k of delta iterations, per robot, at N_T samples.
Right: regmult/invdyn and regmult_batched/invdyn against N_T for one robot at a few k.
Before anything is timed, every method's torques are checked against invdyn (<= 1e-9 relative).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConfigError, SolveError
from . import pinref
from .methods import InvDyn, Pinocchio, RegMult, RegMultBatched, relative_deviation
from .problem import Kernels, StackLayout, make_problem, random_deltas
from .timing import Protocol, Stats, measure

log = logging.getLogger(__name__)

AGREEMENT_TOL = 1e-9
ITERATIONS = (1, 2, 5, 10, 20, 50, 100, 200, 500)
RATIO_SAMPLES = (10, 30, 100, 300, 1000, 3000, 10000)
RATIO_ITERATIONS = (10, 50, 100)


@dataclass(frozen=True)
class BenchConfig:
    robots: tuple[str, ...] = ("scara", "industrial", "lwr")
    samples: int = 1000
    iterations: tuple[int, ...] = ITERATIONS
    repeats: int = 5
    threads: int = 1
    seed: int = 0
    layout: StackLayout = StackLayout.JOINT_NONZERO
    protocol: Protocol = Protocol.WARM
    pinocchio: bool = True
    ratio_robot: str | None = "lwr"
    ratio_samples: tuple[int, ...] = RATIO_SAMPLES
    ratio_iterations: tuple[int, ...] = RATIO_ITERATIONS

    def __post_init__(self):
        for key in ("samples", "repeats", "threads"):
            if getattr(self, key) < 1:
                raise ConfigError(f"bench option {key}: must be at least 1")
        for key in ("iterations", "ratio_samples", "ratio_iterations"):
            values = getattr(self, key)
            if not values or min(values) < 1:
                raise ConfigError(f"bench option {key}: needs positive integers, got {values}")


QUICK = {"iterations": (1, 2, 5, 20, 100), "repeats": 3, "ratio_samples": (10, 100, 1000),
         "ratio_iterations": (10, 100)}


@dataclass
class RobotResult:
    robot: str
    dof: int
    n_beta: int
    nonzero: tuple[int, int]
    samples: int
    invdyn_variant: str
    agreement: dict[str, float]
    iterations: list[int]
    stats: dict[str, list[Stats]] = field(default_factory=dict)


@dataclass
class SweepResult:
    robot: str
    samples: list[int]
    iterations: list[int]
    invdyn_variants: list[str] = field(default_factory=list)  # per N_T
    agreement: dict[int, float] = field(default_factory=dict)
    stats: dict[str, dict[int, list[Stats]]] = field(default_factory=dict)  # method -> k -> per N


def _check(methods, deltas) -> dict[str, float]:
    """Relative deviation of every method from the first (invdyn with delta)."""
    ref = methods[0].torques(deltas)
    dev = {}
    for m in methods[1:]:
        label = f"{m.name}_{m.variant}" if isinstance(m, InvDyn) else m.name
        dev[label] = relative_deviation(m.torques(deltas), ref)
        if dev[label] > AGREEMENT_TOL:
            raise SolveError(f"bench: {label} deviates from invdyn by {dev[label]:.1e} "
                             f"(tolerance {AGREEMENT_TOL:.0e}); nothing was timed")
    return dev


def _choose_invdyn(problem, deltas, repeats: int) -> str:
    """The faster of Newton-Euler in delta and in beta = K delta, for this robot."""
    runs = {v: InvDyn(problem, v).bind(deltas) for v in ("delta", "beta")}
    stats = measure(runs, max(3, repeats))
    return min(stats, key=lambda v: stats[v].median_s)


def bench_robot(kernels: Kernels, cfg: BenchConfig, rng: np.random.Generator) -> RobotResult:
    problem = make_problem(kernels, cfg.samples, rng)
    deltas = random_deltas(kernels.delta0, max(cfg.iterations), rng)
    check = [InvDyn(problem, "delta"), InvDyn(problem, "beta"), RegMult(problem, cfg.layout),
             RegMultBatched(problem, cfg.layout)]
    use_pin = cfg.pinocchio and pinref.available()
    if use_pin:
        check.append(Pinocchio(problem))
    agreement = _check(check, deltas[:min(5, len(deltas))])
    variant = _choose_invdyn(problem, deltas[:10], cfg.repeats)
    methods = [InvDyn(problem, variant), check[2], check[3]] + ([check[4]] if use_pin else [])
    cols = kernels.nonzero_columns
    res = RobotResult(kernels.robot, kernels.n, kernels.base.n_beta,
                      (int(sum(len(c) for c in cols)), kernels.n * kernels.base.n_beta),
                      cfg.samples, variant, agreement, sorted(cfg.iterations),
                      {m.name: [] for m in methods})
    for i, k in enumerate(res.iterations):
        log.info("bench %s: N_T = %d, k = %d", kernels.robot, cfg.samples, k)
        stats = measure({m.name: m.bind(deltas[:k]) for m in methods}, cfg.repeats,
                        cfg.protocol, rotate=i)
        for name, s in stats.items():
            res.stats[name].append(s)
    return res


def bench_sweep(kernels: Kernels, cfg: BenchConfig, rng: np.random.Generator) -> SweepResult:
    ks = sorted(cfg.ratio_iterations)
    deltas = random_deltas(kernels.delta0, max(ks), rng)
    res = SweepResult(kernels.robot, sorted(cfg.ratio_samples), ks)
    res.stats = {name: {k: [] for k in ks} for name in ("invdyn", "regmult", "regmult_batched")}
    for n_samples in res.samples:
        problem = make_problem(kernels, n_samples, rng)
        methods = [InvDyn(problem, "delta"), RegMult(problem, cfg.layout),
                   RegMultBatched(problem, cfg.layout)]
        res.agreement[n_samples] = max(_check(methods, deltas[:3]).values())
        res.invdyn_variants.append(_choose_invdyn(problem, deltas[:10], cfg.repeats))
        methods[0] = InvDyn(problem, res.invdyn_variants[-1])
        for i, k in enumerate(ks):
            log.info("bench sweep %s: N_T = %d, k = %d", kernels.robot, n_samples, k)
            stats = measure({m.name: m.bind(deltas[:k]) for m in methods}, cfg.repeats,
                            cfg.protocol, rotate=i)
            for name, s in stats.items():
                res.stats[name][k].append(s)
    return res


def run_bench(cfg: BenchConfig) -> tuple[list[RobotResult], SweepResult | None]:
    """Both experiments; one generator from `cfg.seed` drives trajectories and deltas."""
    rng = np.random.default_rng(cfg.seed)
    kernels = {}

    def get(robot):
        if robot not in kernels:
            kernels[robot] = Kernels(robot, threads=cfg.threads)
        return kernels[robot]
    robots = [bench_robot(get(r), cfg, rng) for r in cfg.robots]
    sweep = bench_sweep(get(cfg.ratio_robot), cfg, rng) if cfg.ratio_robot else None
    return robots, sweep
