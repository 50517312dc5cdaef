"""Loop-2 internals: the NLP's hand-assembled derivatives (per-keypoint functions mapped and
scattered into the sparse Jacobian and Hessian) against CasADi's own derivatives of the same
NLP, its objective against the reported terms, the memoized determinant against numpy, and the
buffer-bound batched kinematics against plain CasADi calls, also from two threads."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from synth_cli.kinematics import NominalLinks, examples
from synth_cli.kinematics.nlp import Loop2Problem
from synth_cli.kinematics.sparse import determinant
from synth_cli.task import build_trajectory, load_task
from tests.nlp_reference import assert_same_derivatives, reference_solver

TASKS = Path(__file__).resolve().parent.parent / "tasks"
CASES = {"planar": ("planar_pick_place.yaml", examples.planar_rrr),
         "scara": ("scara_pick_place.yaml", examples.scara_rrpr),
         "industrial": ("handling_3t3r.yaml", examples.industrial_6r)}


@pytest.mark.parametrize("n", range(1, 7))
def test_determinant_equals_numpy(n):
    rng = np.random.default_rng(n)
    a = ca.SX.sym("a", n, n)
    f = ca.Function("det", [a], [determinant(a)])
    for _ in range(5):
        m = rng.normal(size=(n, n))
        assert float(f(m)) == pytest.approx(np.linalg.det(m), rel=1e-12, abs=1e-12)


WEIGHTS = {"condition": 0.3, "joint_velocity": 0.2, "size": 0.0}


@pytest.mark.parametrize(("case", "weights"), [("planar", None), ("planar", WEIGHTS),
                                               ("scara", None), ("scara", WEIGHTS),
                                               ("industrial", None)])
def test_nlp_derivatives_equal_casadi_ad(case, weights):
    """grad_f, jac_g and the Hessian of the Lagrangian that IPOPT gets equal the ones CasADi
    derives itself from the NLP's f and g (expanded to SX), at random points and multipliers;
    the same for both determinant signs and another nominal link model."""
    task_file, make = CASES[case]
    task = load_task(TASKS / task_file)
    if weights:
        task = dataclasses.replace(task, objective=dataclasses.replace(task.objective,
                                                                       **weights))
    problem = Loop2Problem(make(), task, build_trajectory(task))
    solver, *_ = problem.nlp
    spec, _ = problem._spec
    reference = reference_solver(spec)
    rng = np.random.default_rng(7)
    ng = solver.size_out("g")[0]
    for sign in (1.0, -1.0):
        x = rng.normal(size=problem.nx) * 0.5
        p = np.concatenate([[sign], NominalLinks(3.0, 0.7).vector(problem.n)])
        lam_g = rng.normal(size=ng)
        assert_same_derivatives(solver, reference, x, p, lam_g)


@pytest.mark.parametrize(("case", "weights"), [("planar", WEIGHTS), ("scara", None),
                                               ("industrial", WEIGHTS)])
def test_nlp_objective_equals_reported_terms(case, weights):
    """The NLP's objective (lifted torques, per-keypoint parts plus the size term) equals the
    reported total (model torques) where the lifted torques are the model's, as `pack` sets
    them: the two codings of the weighted objective agree."""
    from synth_cli.kinematics.problems import cached_problem
    from synth_cli.kinematics.starts import generate_starts

    task_file, make = CASES[case]
    task = load_task(TASKS / task_file)
    if weights:
        task = dataclasses.replace(task, objective=dataclasses.replace(task.objective,
                                                                       **weights))
    problem, kin, _ = cached_problem(make(), task, build_trajectory(task))
    solver, terms, *_ = problem.nlp
    links = NominalLinks(2.0, 0.9)
    starts, _ = generate_starts(problem, kin, np.random.default_rng(3), 3)
    assert starts
    for st in starts:
        x = problem.pack(st.rho, st.centre, st.q, st.qd, st.qdd, links)
        p = problem.parameters(links, st.sign)
        f = float(solver.get_function("nlp_f")(x, p))
        total = float(terms(x, links.vector(problem.n))[4])
        assert f == pytest.approx(total, rel=1e-10, abs=1e-12)


def test_batch_kinematics_equal_casadi_calls_and_thread_safe():
    import threading

    from synth_cli.kinematics.ik import BatchKinematics

    task_file, make = CASES["industrial"]
    task = load_task(TASKS / task_file)
    problem = Loop2Problem(make(), task, build_trajectory(task))
    kin = BatchKinematics(problem)
    rng = np.random.default_rng(11)
    rho = (problem.rho_lo + problem.rho_hi) / 2
    batches = [rng.uniform(-2, 2, (64, problem.n)) for _ in range(8)]

    def reference(q):
        p, r, j = [], [], []
        for qi in q:
            pi, r9, ji = problem.kin(qi, rho)
            p.append(np.asarray(pi).ravel())
            r.append(np.asarray(r9).reshape(3, 3, order="F"))
            j.append(np.asarray(ji))
        return np.array(p), np.array(r), np.array(j)
    expected = [reference(q) for q in batches]
    for q, want in zip(batches, expected):
        for got, ref in zip(kin.pose_jacobian(q, rho), want):
            np.testing.assert_allclose(got, ref, rtol=0, atol=1e-14)
    qd = rng.normal(size=(64, problem.n))
    jdq = np.array([np.asarray(problem.jdq(qi, qdi, rho)).ravel()
                    for qi, qdi in zip(batches[0], qd)])
    np.testing.assert_allclose(kin.jdot_qd(batches[0], qd, rho), jdq, rtol=0, atol=1e-12)

    errors = []

    def worker(order):
        for _ in range(20):
            for k in order:
                got = kin.pose_jacobian(batches[k], rho)
                if not all(np.allclose(g, w, rtol=0, atol=1e-14)
                           for g, w in zip(got, expected[k])):
                    errors.append(k)
    threads = [threading.Thread(target=worker, args=(order,))
               for order in (range(8), range(7, -1, -1))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
