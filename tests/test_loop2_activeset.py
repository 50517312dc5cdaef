"""Loop 2's clearance rows as an active set (kinematics/activeset.py) and the start screening
against collisions (kinematics/starts.py): what they accept holds in the full NLP and in the
exact distances."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from synth_cli.bodies import BodySettings
from synth_cli.kinematics import NominalLinks, examples
from synth_cli.kinematics.activeset import solve_start
from synth_cli.kinematics.problems import cached_problem
from synth_cli.kinematics.starts import generate_starts
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _planar(self_collision=True, radius=0.02):
    task = load_task(TASKS / "planar_pick_place.yaml")
    task = dataclasses.replace(task, bodies=BodySettings(link_radius_m=radius,
                                                         self_collision=self_collision))
    problem, kin, _ = cached_problem(examples.planar_rrr(), task, build_trajectory(task))
    return task, problem, kin


def _x0(problem, st):
    lbx, ubx = problem.x_bounds()
    return np.clip(problem.pack(st.rho, st.centre, st.q, st.qd, st.qdd, NominalLinks()),
                   lbx, ubx), lbx, ubx


def test_screening_discards_colliding_starts():
    """Every screened start clears by the safety distance at every keypoint (exact
    distances); the same samples screened without bodies include colliding ones (thick
    links, so that collisions are common)."""
    task, problem, kin = _planar(radius=0.08)
    safety = task.environment.safety_distance_m
    starts, _ = generate_starts(problem, kin, np.random.default_rng(4), 16)
    assert starts and all(s.screened for s in starts)
    for st in starts:
        assert problem.rowfns.clearances(st.q, st.rho).values.min() >= safety
    _, free, free_kin = _planar(self_collision=False, radius=0.08)
    loose, _ = generate_starts(free, free_kin, np.random.default_rng(4), 16)
    worst = [problem.rowfns.clearances(st.q, st.rho).values.min() for st in loose]
    assert min(worst) < safety  # the check can fail: unscreened samples collide


def test_pruned_sampling_gives_the_same_starts(monkeypatch):
    """starts.PRUNE (samples that fail the first keypoint are not carried along the others):
    the same screened starts bit for bit as without, and as many samples drawn, with thick
    links (collisions at the first keypoint are common) and without bodies; samples were
    pruned (IK failures, collisions)."""
    from synth_cli.kinematics import starts as S
    pruned = []
    real_batch = S._batch

    def batch(problem, kin, rho, q, prune=False):
        out = real_batch(problem, kin, rho, q, prune)
        pruned.append(int(np.isinf(out[5][:, 1:]).any(axis=1).sum()) if prune else 0)
        return out

    monkeypatch.setattr(S, "_batch", batch)
    for self_collision in (True, False):
        _, problem, kin = _planar(self_collision=self_collision, radius=0.08)
        got = {}
        for prune in (False, True):
            monkeypatch.setattr(S, "PRUNE", prune)
            got[prune] = generate_starts(problem, kin, np.random.default_rng(4), 16)
        (a, drawn_a), (b, drawn_b) = got[False], got[True]
        assert drawn_a == drawn_b and len(a) == len(b) and a
        for x, y in zip(a, b):
            for name in ("rho", "centre", "q", "qd", "qdd"):
                assert np.array_equal(getattr(x, name), getattr(y, name)), name
            assert (x.sign, x.screened, x.violation) == (y.sign, y.screened, y.violation)
    assert sum(pruned) > 0


def test_rounds_drawn_together_give_the_same_starts(monkeypatch):
    """Sampling rounds drawn and carried along together where bodies are checked
    (`starts._ahead`): the same starts bit for bit, the same number of samples drawn and the
    same generator state afterwards as one round at a time, also where the later rounds of
    such a draw were not needed (the generator set back); without bodies one at a time."""
    from synth_cli.kinematics import starts as S
    real_ahead, real_batch = S._ahead, S._batch
    sizes, seen = [], set()

    def batch(problem, kin, rho, q, prune=False):
        sizes.append(rho.shape[0])
        return real_batch(problem, kin, rho, q, prune)

    monkeypatch.setattr(S, "_batch", batch)
    for self_collision, radius, cases in ((True, 0.04, ((8, 6), (9, 16))),
                                          (True, 0.08, ((4, 16), (5, 24))),
                                          (False, 0.08, ((4, 16),))):
        _, problem, kin = _planar(self_collision=self_collision, radius=radius)
        for seed, count in cases:
            got = {}
            for together in (False, True):
                monkeypatch.setattr(S, "_ahead", real_ahead if together else
                                    (lambda *a: 1))
                sizes.clear()
                rng = np.random.default_rng(seed)
                got[together] = (*generate_starts(problem, kin, rng, count), rng.random(),
                                 list(sizes))
            (a, drawn_a, next_a, sizes_a), (b, drawn_b, next_b, sizes_b) = got[False], got[True]
            assert drawn_a == drawn_b and next_a == next_b and len(a) == len(b) and a
            for x, y in zip(a, b):
                for name in ("rho", "centre", "q", "qd", "qdd"):
                    assert np.array_equal(getattr(x, name), getattr(y, name)), name
                assert (x.sign, x.screened, x.violation) == (y.sign, y.screened, y.violation)
            if not self_collision:
                assert sizes_b == sizes_a
            elif len(sizes_b) < len(sizes_a):
                seen.add("together")
            if sum(sizes_b) > drawn_b:
                seen.add("dropped")
    assert seen == {"together", "dropped"}  # both cases occurred


def test_active_set_results_satisfy_every_clearance_row():
    """A converged run's x satisfies every clearance row of the full NLP; where the NLP
    without rows ends in a collision, more steps follow (from the start: another local
    optimum, not necessarily a worse one)."""
    task, problem, kin = _planar()
    starts, _ = generate_starts(problem, kin, np.random.default_rng(task.seed), 6)
    tol = task.solver.constr_viol_tol
    free_solver, _, lbg, ubg = problem.nlp_free
    more = 0
    for st in starts:
        x0, lbx, ubx = _x0(problem, st)
        p = problem.parameters(NominalLinks(), st.sign)
        run = solve_start(problem, kin, x0, lbx, ubx, p)
        if run.status not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            continue
        assert np.asarray(problem.rowfns.clearance_values(run.x)).min() >= -tol
        if run.steps > 1:
            more += 1
            free = free_solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, p=p)
            assert np.asarray(problem.rowfns.clearance_values(free["x"])).min() < -tol
    assert more  # the planar optimum without bodies collides (test_collision_synthesis)


def test_known_rows_start_bounded_and_results_satisfy_every_row():
    """With the rows an earlier start needed (`known`, as multistart.py passes them), the
    first step bounds them (self-collision pairs as separating planes: x keeps its layout),
    and a converged result satisfies every clearance row of the full NLP."""
    task, problem, kin = _planar()
    starts, _ = generate_starts(problem, kin, np.random.default_rng(task.seed), 6)
    tol = task.solver.constr_viol_tol
    known, used = None, 0
    for st in starts:
        x0, lbx, ubx = _x0(problem, st)
        run = solve_start(problem, kin, x0, lbx, ubx, problem.parameters(NominalLinks(),
                                                                         st.sign), known=known)
        assert run.x.size == problem.nx
        if known is not None:
            assert np.all(run.rows[known])
            used += 1
        if run.status not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
            continue
        assert np.asarray(problem.rowfns.clearance_values(run.x)).min() >= -tol
        if run.rows is not None and run.rows.any():
            known = run.rows if known is None else known | run.rows
    assert used


def test_without_rows_one_plain_solve():
    """Nothing checked: one IPOPT solve of the plain NLP, the same x bit for bit."""
    task, problem, kin = _planar(self_collision=False)
    assert problem.rowfns.n_clearance == 0 and problem.nlp_free is problem.nlp
    st = generate_starts(problem, kin, np.random.default_rng(2), 1)[0][0]
    x0, lbx, ubx = _x0(problem, st)
    p = problem.parameters(NominalLinks(), st.sign)
    solver, _, lbg, ubg = problem.nlp
    plain = np.asarray(solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, p=p)["x"]).ravel()
    run = solve_start(problem, kin, x0, lbx, ubx, p)
    assert run.steps == 1 and np.array_equal(run.x, plain)


def test_rows_ipopt_options_only_in_the_nlps_with_rows(monkeypatch):
    """nlp.ROWS_IPOPT reaches the NLPs with clearance rows or separating planes (the full NLP
    and `nlp_rows`, cold and warm), not the NLP without rows, nor any NLP of a problem
    without bodies (whose one NLP is its `nlp_free`)."""
    from synth_cli.kinematics import nlp as N
    marker = {"ipopt.max_soc": 0}
    monkeypatch.setattr(N, "ROWS_IPOPT", marker)
    task = load_task(TASKS / "planar_pick_place.yaml")
    traj = build_trajectory(task)
    problem = N.Loop2Problem(examples.planar_rrr(), task, traj)
    assert problem.rowfns.n_clearance and problem.rowfns.plane_units
    problem.nlp_free  # noqa: B018
    problem.nlp  # noqa: B018
    unit = problem.rowfns.plane_unit_of_row
    plane_row = int(np.flatnonzero(unit >= 0)[0])
    problem.nlp_rows((plane_row,))
    problem.nlp_rows((plane_row,), warm=True)
    specs = problem._specs
    assert "ipopt.max_soc" not in specs[()][1]
    assert specs[None][1]["ipopt.max_soc"] == 0
    with_planes = [k for k in specs if isinstance(k, tuple) and len(k) == 2
                   and isinstance(k[1], tuple) and k[1]]
    assert with_planes and all(specs[k][1]["ipopt.max_soc"] == 0 for k in with_planes)
    free_task = dataclasses.replace(task, bodies=dataclasses.replace(task.bodies,
                                                                     self_collision=False))
    free = N.Loop2Problem(examples.planar_rrr(), free_task, traj)
    assert not free.rowfns.n_clearance
    free.nlp_free  # noqa: B018
    assert all("ipopt.max_soc" not in opts for _, opts in free._specs.values())
