"""One structure through loops 2 and 3: the job a worker runs.

    loop 2 (IPOPT) -> K kinematic candidates
    for each candidate: regressor stack (cached) -> loop 3 (GA) -> best drive train and tubes
    update loop 2's nominal link model with the selected drives and tubes (per joint: drive
    masses, tube densities) and, when loop 2 checks clearances, its bodies with the selected
    sizes (tube outer radii, drive housings: `bodies.selected_sizes`); solve loop 2 again
    warm-started from the best design so far (one start; the links are NLP parameters, the
    body sizes are constants of a second NLP built for them) and select its drive train;
    repeat (at most MAX_ROUNDS rounds) until the selection no longer changes or a round ends
    worse than the best design so far (STOP_AFTER_WORSE_ROUND). The result is the best design
    of all rounds, checked once more on every sample with its real sizes.

Timings: "loop2" is loop 2 over all rounds, "loop2_warm" the part spent in rounds 2 and 3.

Never raises: every failure becomes a StructureResult with status and reason.
"""

from __future__ import annotations

import logging
import re
import time
import traceback
import zlib
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import SynthError
from ..results import Status, StructureResult

log = logging.getLogger(__name__)

MAX_ROUNDS = 3
# a round after one that ended worse than the best design so far is skipped (that round
# warm-started from the best design already and did not improve it; the next one would start
# from it again). False: every round up to MAX_ROUNDS while the selection changes.
# docs/performance.md "Issue 15: loop 2's multistart and rounds"
STOP_AFTER_WORSE_ROUND = True


def structure_seed(seed: int, name: str) -> np.random.SeedSequence:
    """The seed of one structure: independent of the executor and of the worker count."""
    return np.random.SeedSequence([int(seed), zlib.crc32(name.encode())])


@dataclass
class _Best:
    candidate: object
    stack: object
    problem: object
    design: object


def task_catalogs(task):
    """The task's catalogs (the files it names, synth's own catalogs for the others),
    validated together with the task's drive-train settings."""
    from ..catalog import DEFAULT_DIR, load_gears, load_linear_drives, load_motors, load_tubes
    from ..catalog.schema import Catalogs
    from ..errors import ConfigError

    c = task.catalogs
    cat = Catalogs(motors=load_motors(c.motors or DEFAULT_DIR / "motors.yaml"),
                   gears=load_gears(c.gears or DEFAULT_DIR / "gears.yaml"),
                   linear_drives=load_linear_drives(c.linear_drives
                                                    or DEFAULT_DIR / "linear_drives.yaml"),
                   tubes=load_tubes(c.tubes or DEFAULT_DIR / "tubes.yaml"))
    try:
        cat.tubes.material(task.drivetrain.material)
    except KeyError:
        names = ", ".join(m.name for m in cat.tubes.materials)
        raise ConfigError(f"{task.source}: drivetrain.material: {task.drivetrain.material!r} "
                          f"is not in the tube catalog ({names})") from None
    return cat


def _payload(task):
    from ..selection import Payload

    p = task.payload
    i = np.asarray(p.inertia_kgm2, dtype=float)
    return Payload(p.mass_kg, tuple(p.com_m),
                   (i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2]))


def _margins(design, n: int) -> dict[str, np.ndarray]:
    """constraint value/limit - 1 per (kind, joint) -> margins[kind][joint] = 1 - used/limit."""
    out: dict[str, np.ndarray] = {}
    for name, value in design.constraints:
        if name.startswith("clearance:"):
            continue  # per pair, stored as the clearance of the final design
        m = re.fullmatch(r"(.*?)(\d+)", name)
        kind, index = (m.group(1), int(m.group(2)) - 1) if m else (name, 0)
        out.setdefault(kind, np.full(n, np.nan))[index] = -value
    return out


def _lightest_tube_kg_m(space) -> float:
    """Linear density of the lightest tube in the catalog (wall thinner than the radius)."""
    od = np.asarray(space.catalogs.tubes.outer_diameters_m, dtype=float)[:, None] / 2
    wall = np.asarray(space.catalogs.tubes.wall_thicknesses_m, dtype=float)[None, :]
    area = np.where(wall < od, np.pi * (od**2 - np.maximum(od - wall, 0.0) ** 2), np.inf)
    return float(space.density_kg_m3 * area.min()) if np.isfinite(area.min()) else 0.0


def _nominal_links(design, space, links_cls):
    """Loop 2's nominal model from a selected design, per joint: the drive mass (motor and
    transmission) of each joint and the linear density (tube mass / tube length) of each link;
    links without a tube (shorter than 1 mm at this design) get the catalog's lightest tube."""
    x = np.asarray([design.genome])
    drives = space.drive_properties(x)
    lam = np.full(space.n, _lightest_tube_kg_m(space))
    if space.tube_links:
        tubes = space.tube_properties(x)
        for k, i in enumerate(space.tube_links):
            lam[i] = tubes["mass"][k, 0] / space.geometry.tube_length(i)
    return links_cls(mass_per_length_kg_m=tuple(float(v) for v in lam),
                     joint_mass_kg=tuple(float(v) for v in drives["mass"][:, 0]))


def _accuracy(acc):
    """The task's accuracy section as loop-3 settings (None stays None)."""
    if acc is None:
        return None
    from ..selection.settings import Accuracy
    return Accuracy(**{f: getattr(acc, f) for f in acc.__dataclass_fields__})


def _accuracy_report(problem, design):
    """The accuracy figures of the stored design (None when the task has no accuracy)."""
    evaluator = problem.evaluate.accuracy
    if evaluator is None:
        return None
    from ..selection.accuracy import design_report
    return design_report(evaluator, design.genome)


def _score(design) -> float:
    """The first objective of the best design (mass in kg, energy in J or deflection in m)."""
    best = design.best
    return {"mass": best.mass_kg, "energy": best.energy_j,
            "deflection": best.deflection_m}[design.objectives[0].value]


def _front(problem, result):
    """The Pareto front of a multi-objective selection, its objectives re-evaluated in float64
    by the problem's own evaluator (None for one objective)."""
    from ..results.pareto import front_of

    if len(result.objectives) < 2 or not result.pareto:
        return None
    X = np.array([d.genome for d in result.pareto], dtype=np.int64)
    values = problem.evaluate(X).objectives(result.objectives)
    return front_of([o.value for o in result.objectives], values, result.pareto,
                    problem.space.n)


def _note_stage(path: Path, stage: str) -> None:
    """The current stage of a running structure, for the progress display (best effort)."""
    try:
        path.write_text(stage)
    except OSError:
        pass


def run_structure(spec) -> StructureResult:
    """The job of one structure (spec: pipeline.run.JobSpec)."""
    try:
        return _run(spec)
    except SynthError as exc:
        return StructureResult(spec.structure, Status.FAILED, message=str(exc))
    except Exception as exc:  # noqa: BLE001 - a failing structure must not stop the batch
        log.debug("structure %s failed:\n%s", spec.structure, traceback.format_exc())
        return StructureResult(spec.structure, Status.FAILED,
                               message=f"{type(exc).__name__}: {exc}")
    finally:
        if spec.status_dir:
            (Path(spec.status_dir) / spec.structure).unlink(missing_ok=True)


def _run(spec) -> StructureResult:
    from ..kinematics import NominalLinks, synthesize
    from .bodies import candidate_budgets, final_bodies, selected_sizes, with_sizes
    from ..regressors import regressor_stack
    from ..selection import SelectionSettings, design_problem, select_drivetrain
    from ..structures import get_structure
    from ..task import build_trajectory
    from .warm import job_task

    timings: dict[str, float] = {}

    status = Path(spec.status_dir) / spec.structure if spec.status_dir else None

    def timed(stage, fn, *a, **k):
        t0 = time.perf_counter()
        if status is not None:
            _note_stage(status, stage)
        try:
            return fn(*a, **k)
        finally:
            timings[stage] = timings.get(stage, 0.0) + time.perf_counter() - t0

    task = job_task(spec.task_text, spec.task_path)  # parsed once per process
    structure = get_structure(spec.structure)
    rng_kin, rng_sel = (np.random.default_rng(s)
                        for s in structure_seed(spec.seed, structure.name).spawn(2))
    traj = timed("trajectory", build_trajectory, task)
    catalogs, payload = task_catalogs(task), _payload(task)
    d = task.drivetrain
    settings = SelectionSettings(objectives=d.objective, material=d.material,
                                 safety_factor=d.safety_factor, stress=d.stress,
                                 population=d.population, generations=d.generations,
                                 stall_generations=d.stall_generations,
                                 accuracy=_accuracy(task.accuracy))
    gravity = np.asarray(task.gravity_m_s2, dtype=float)
    cache = spec.cache if spec.cache else None
    links = NominalLinks()
    round_task = task  # loop 2's task of this round: its bodies have the selected sizes
    selection, best, kin = None, None, None
    population = None  # the final population of the best design so far (drivetrain.warm_start)
    rounds = 0
    for rounds in range(1, MAX_ROUNDS + 1):
        t_loop2 = time.perf_counter()
        # rounds 2 and 3 refine the best design so far: one warm start from its kinematics
        kin = timed("loop2", synthesize, structure, round_task, rng_kin, trajectory=traj,
                    links=links, warm_start=(best.candidate,) if best is not None else ())
        if rounds > 1:
            timings["loop2_warm"] = (timings.get("loop2_warm", 0.0)
                                     + time.perf_counter() - t_loop2)
        if not kin.feasible:
            if best is None:
                return StructureResult(structure.name, Status.INFEASIBLE,
                                       message=f"loop 2: {kin.reason}",
                                       structure=structure.to_json(), timings_s=timings)
            break  # keep the previous round's design
        round_best = None
        for cand in kin.candidates:
            stack = timed("regressors", regressor_stack, cand.chain, cand.rho_vector, cand.q,
                          cand.qd, cand.qdd, gravity, cand.t_s, cache=cache)
            budgets, radii = candidate_budgets(round_task, cand)
            design = timed("loop3", select_drivetrain, stack, catalogs, payload, rng_sel,
                           settings, budgets=budgets, radii=radii,
                           initial=population if d.warm_start else None)
            if design.feasible and (round_best is None or
                                    _score(design) < _score(round_best.design)):
                problem = design.problem if design.problem.settings == settings else \
                    design_problem(stack, catalogs, payload, settings, budgets=budgets,
                                   radii=radii)
                round_best = _Best(cand, stack, problem, design)
                if best is None or _score(design) < _score(best.design):
                    population = design.population  # later GAs start from the best so far
        if round_best is None:
            if best is None:
                return StructureResult(structure.name, Status.INFEASIBLE,
                                       message=f"loop 3: no feasible drive train for any of "
                                               f"{len(kin.candidates)} kinematic candidates",
                                       structure=structure.to_json(), timings_s=timings)
            break
        new_selection = (round_best.design.best.motors, round_best.design.best.transmissions,
                         round_best.design.best.tubes)
        worse = best is not None and _score(round_best.design) > _score(best.design)
        if not worse:
            best = round_best  # a round may also end worse: the best design of all rounds wins
        if new_selection == selection or (worse and STOP_AFTER_WORSE_ROUND):
            break
        selection = new_selection
        links = _nominal_links(round_best.design.best, round_best.problem.space, NominalLinks)
        if round_best.candidate.check.clearances is not None:  # loop 2 checks the bodies
            round_task = with_sizes(task, selected_sizes(task, round_best.problem.space,
                                                         round_best.design.best.genome))
    result = _result(structure, best, timings, rounds, payload)
    bodies = final_bodies(task, best.candidate, best.problem.space, best.design.best.genome)
    result.bodies, result.clearance_pairs = bodies["bodies"], tuple(map(tuple, bodies["pairs"]))
    result.clearance_min_m, result.clearance_sample = bodies["min_m"], bodies["sample"]
    # loop 3's radius rows keep the tubes and the drive housings inside loop 2's clearance;
    # the exact check with the real sizes stays the authority: never report a collision ok
    if not bodies["ok"]:
        (body, other), k, value = bodies["worst"]
        result.status = Status.INFEASIBLE
        result.message = (f"final design: {body} comes within {other} at t = "
                          f"{best.candidate.t_s[k]:.3f} s (clearance {value * 1000:.1f} mm)")
    return result


def _result(structure, best: _Best, timings, rounds, payload) -> StructureResult:
    from ..selection.parts import design_parts

    design, space, stack, cand = best.design.best, best.problem.space, best.stack, best.candidate
    parts = design_parts(space, design.genome, payload.mass_kg)
    x = np.asarray([design.genome])
    delta = np.asarray(space.delta(x)).reshape(-1)
    drives = space.drive_properties(x)
    rotor = drives["j_reflected"][:, 0]
    ratio = drives["ratio"][:, 0]
    limits = {"peak_torque": np.minimum(drives["t_peak"][:, 0] * ratio, drives["out_peak"][:, 0]),
              "rated_torque": np.minimum(drives["t_rated"][:, 0] * ratio,
                                         drives["out_rated"][:, 0]),
              "max_speed": np.minimum(drives["w_max"][:, 0], drives["in_w_max"][:, 0]) / ratio}
    tau = stack.torques(delta) + cand.qdd * rotor
    objectives = {"mass_kg": design.mass_kg, "loop2_total": cand.objectives.total,
                  "effort_n2m2": cand.objectives.effort_n2m2, "size_m": cand.objectives.size_m,
                  "rounds": float(rounds)}
    if design.energy_j is not None:
        objectives["energy_j"] = design.energy_j
    if design.deflection_m is not None:
        objectives["deflection_m"] = design.deflection_m
    return StructureResult(
        name=structure.name, status=Status.OK, message="", structure=structure.to_json(),
        chain=replace(structure, joints=cand.chain.joints).to_json(),
        timings_s=timings, objective=_score(best.design), objectives=objectives,
        rho=cand.rho_vector, rho_names=tuple(k for k, _ in cand.rho),
        base=np.asarray(cand.base_transform), ee=cand.chain.ee.matrix(dict(cand.chain.nominal)),
        q=cand.q, qd=cand.qd, qdd=cand.qdd, delta=delta, rotor_inertia_kgm2=rotor,
        motor=design.motors, gear=design.transmissions, tau=tau,
        margins=_margins(design, len(structure.joints)), limits=limits,
        tubes=parts["tubes"], material=best.problem.settings.material, drives=parts["drives"],
        mass_breakdown=parts["mass"], pareto=_front(best.problem, best.design),
        accuracy=_accuracy_report(best.problem, design))
