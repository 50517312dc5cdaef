"""Loop 2: closed-form optimum, FK of q(t) reproduces the trajectory, qd/qdd agree with finite
differences, seeds reproduce, unreachable tasks are infeasible results with a reason."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from synth_cli.dof import TaskDoF
from synth_cli.kinematics import ResultStatus, SolverStatus, examples, synthesize
from synth_cli.kinematics.nlp import (CONDITION_MARGIN, SIZE_SMOOTHING_M, Loop2Problem, mu_bound,
                                      select_keypoints)
from synth_cli.symbolic import build_model
from synth_cli.task import build_trajectory, load_task, parse_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"
CASES = {"planar": ("planar_pick_place.yaml", examples.planar_rrr),
         "scara": ("scara_pick_place.yaml", examples.scara_rrpr),
         "industrial": ("handling_3t3r.yaml", examples.industrial_6r)}


@pytest.fixture(scope="module")
def solved():
    out = {}
    for key, (task_file, make) in CASES.items():
        task = load_task(TASKS / task_file)
        out[key] = (task, build_trajectory(task),
                    synthesize(make(), task, np.random.default_rng(task.seed)))
    return out


# -- closed-form optimum ---------------------------------------------------------------------
RADIAL = {"name": "radial", "dof": "2T1R", "trajectory": {
    "waypoints": [[0.3, 0.0, 0.0], [0.5, 0.0, 0.0]]}, "n_samples": 200,
    "base": {"yaw_free": False}, "link_lengths": {"a_m": [0.05, 1.0]},
    "joint_limits": {"revolute_rad": [-3.1, 3.1]},
    "conditioning": {"max_condition": 10, "characteristic_length_m": 0.3},
    "objective": {"effort": 0.0, "size": 1.0},
    "solver": {"keypoints": 10, "starts": 4, "candidates": 2}}


def _mu_planar(a2, a3, r, length):
    """mu of the scaled Jacobian of a planar RRR (tool 0) reaching radius r, in closed form:
    det = a2 a3 sin(elbow) / L^2, |Js|_F^2 = (2 py^2 + px^2 + (px - a2)^2) / L^2 + 3."""
    c = (r**2 - a2**2 - a3**2) / (2 * a2 * a3)
    reach = np.abs(c) <= 1
    c = np.clip(c, -1, 1)
    s = np.sqrt(1 - c**2)
    px, py = a2 + a3 * c, a3 * s
    det = a2 * a3 * s / length**2
    fro2 = (2 * py**2 + px**2 + (px - a2) ** 2) / length**2 + 3
    return np.where(reach, det / (fro2 / 3) ** 1.5, -1.0)


def _size(a2, a3):
    return np.sqrt(a2**2 + SIZE_SMOOTHING_M**2) + np.sqrt(a3**2 + SIZE_SMOOTHING_M**2)


def _best_on_grid(a2s, a3s, radii, length, mu_min):
    """Brute force: the smallest size among the grid points feasible in closed form."""
    a2, a3 = np.meshgrid(a2s, a3s, indexing="ij")
    ok = np.ones_like(a2, dtype=bool)
    for r in radii:
        ok &= _mu_planar(a2, a3, r, length) >= mu_min
    cost = np.where(ok, _size(a2, a3), np.inf)
    return cost.min()


def test_planar_rrr_minimum_size_matches_closed_form_brute_force():
    """Minimum size of a planar RRR on a radial line, subject to the conditioning bound (in
    closed form above): the IPOPT optimum is feasible, no worse than the best point of a global
    1 mm grid, and no point of a fine grid around it is better."""
    task = parse_task(RADIAL, Path("radial.yaml"))
    result = synthesize(examples.planar_rrr(), task, np.random.default_rng(0))
    assert result.feasible, result.reason
    best = result.candidates[0]
    radii = np.linalg.norm(select_keypoints(build_trajectory(task), 10).position_m, axis=1)
    mu_min = mu_bound(CONDITION_MARGIN * 10, 3)
    a2, a3 = best.rho_dict["a2"], best.rho_dict["a3"]
    cost = _size(a2, a3)
    assert best.objectives.size_m == pytest.approx(cost, rel=1e-9)
    mus = [_mu_planar(a2, a3, r, 0.3) for r in radii]
    assert min(mus) >= mu_min * (1 - 1e-6)
    assert min(mus) == pytest.approx(mu_min, rel=1e-4)  # the bound is what limits the size
    coarse = _best_on_grid(np.arange(0.05, 1.0, 1e-3), np.arange(0.05, 1.0, 1e-3), radii, 0.3,
                           mu_min)
    assert cost <= coarse + 1e-9
    fine = _best_on_grid(np.arange(a2 - 5e-3, a2 + 5e-3, 2e-5),
                         np.arange(a3 - 5e-3, a3 + 5e-3, 2e-5), radii, 0.3, mu_min)
    assert fine >= cost - 1e-6
    assert best.check.ok and best.check.max_condition <= 10


def test_mu_bound_implies_the_condition_bound():
    rng = np.random.default_rng(3)
    for n in (3, 4, 6):
        kappa = 8.0
        bound = mu_bound(kappa, n)
        worst = 0.0
        for _ in range(3000):
            u, _ = np.linalg.qr(rng.normal(size=(n, n)))
            v, _ = np.linalg.qr(rng.normal(size=(n, n)))
            sv = np.exp(rng.uniform(0, np.log(3 * kappa), n))
            a = u @ np.diag(sv) @ v.T
            mu = abs(np.linalg.det(a)) / (np.sum(a**2) / n) ** (n / 2)
            if mu >= bound:
                worst = max(worst, np.linalg.cond(a))
        assert worst <= kappa * (1 + 1e-9)
        # tight: singular values (kappa, s, ..., s, 1) with the best s reach the bound
        s = np.linspace(1, kappa, 20001)
        mu = kappa * s ** (n - 2) / ((kappa**2 + 1 + (n - 2) * s**2) / n) ** (n / 2)
        assert bound == pytest.approx(mu.max())


# -- along the whole trajectory ----------------------------------------------------------------
def _fk(candidate):
    model = build_model(candidate.chain)
    fk = model.fk.map(len(candidate.t_s))
    rho = np.tile(candidate.rho_vector[:, None], (1, len(candidate.t_s)))
    _, t_ee = fk(candidate.q.T, rho)
    t_ee = np.asarray(t_ee).reshape(4, len(candidate.t_s), 4).transpose(1, 0, 2)
    return t_ee[:, :3, 3], t_ee[:, :3, :3]


@pytest.mark.parametrize("key", sorted(CASES))
def test_forward_kinematics_of_q_reproduces_the_trajectory(solved, key):
    task, traj, result = solved[key]
    assert result.feasible, result.reason
    assert 1 <= len(result.candidates) <= task.solver.candidates
    for cand in result.candidates:
        assert cand.q.shape == (traj.n, cand.chain.n)
        pos, rot = _fk(cand)
        nt = task.dof.n_translations
        assert np.abs(pos[:, :nt] - traj.position_m[:, :nt]).max() < 1e-8
        if task.dof is TaskDoF.GENERAL:
            assert np.abs(rot - traj.rotation).max() < 1e-8
        else:  # only the yaw is prescribed: the rotation relative to the start agrees
            rel = rot @ rot[0].T
            rel_des = traj.rotation @ traj.rotation[0].T
            assert np.abs(rel - rel_des).max() < 1e-8
        # joint limits in the candidate's own chain, conditioning along all samples
        for j, joint in enumerate(cand.chain.joints):
            lo, hi = (task.joint_limits.revolute_rad if joint.type.value == "R"
                      else task.joint_limits.prismatic_m)
            assert lo - 1e-12 <= cand.q[:, j].min() and cand.q[:, j].max() <= hi + 1e-12
        assert cand.check.ok and cand.check.max_condition <= task.conditioning.max_condition
        for name, value in cand.rho:
            assert np.isfinite(value)
        b = cand.base_transform
        assert np.allclose(b[:3, 3], [v for k, v in cand.base if k in "xyz"])


@pytest.mark.parametrize("key", sorted(CASES))
def test_qd_qdd_agree_with_finite_differences_of_q(solved, key):
    _, traj, result = solved[key]
    cand = result.candidates[0]
    t = cand.t_s
    for value, rate in ((cand.q, cand.qd), (cand.qd, cand.qdd)):
        fd = np.gradient(value, t, axis=0)
        scale = np.abs(rate).max()
        err = np.abs(fd[1:-1] - rate[1:-1])
        assert err.max() < 2e-2 * scale  # jerk jumps at the waypoints
        assert np.median(err) < 1e-3 * scale


def test_candidates_are_distinct_and_sorted(solved):
    for _, _, result in solved.values():
        totals = [c.objectives.total for c in result.candidates]
        assert totals == sorted(totals)
        for a, b in zip(result.candidates, result.candidates[1:]):
            assert abs(a.objectives.effort_n2m2 - b.objectives.effort_n2m2) > 1e-6 or \
                abs(a.objectives.size_m - b.objectives.size_m) > 1e-6
        assert all(isinstance(s.status, SolverStatus) for s in result.starts)


def test_same_seed_same_candidates_other_seed_other_starts():
    task = load_task(TASKS / "scara_pick_place.yaml")
    traj = build_trajectory(task)
    runs = [synthesize(examples.scara_rrpr(), task, np.random.default_rng(seed),
                       trajectory=traj) for seed in (11, 11, 12)]
    a, b, c = runs
    assert len(a.candidates) == len(b.candidates)
    for x, y in zip(a.candidates, b.candidates):
        assert x.rho == y.rho
        assert np.array_equal(x.q, y.q) and np.array_equal(x.qdd, y.qdd)
        assert x.objectives == y.objectives
    assert [s.objective for s in a.starts] != [s.objective for s in c.starts]


def test_unreachable_trajectory_is_an_infeasible_result_with_a_reason():
    raw = dict(RADIAL, trajectory={"waypoints": [[2.0, 0.0, 0.0], [2.2, 0.0, 0.0]]},
               link_lengths={"a_m": [0.05, 0.3]})
    task = parse_task(raw, Path("far.yaml"))
    result = synthesize(examples.planar_rrr(), task, np.random.default_rng(0))
    assert result.status is ResultStatus.INFEASIBLE
    assert not result.candidates
    assert "reach" in result.reason


def test_ipopt_status_enum():
    assert SolverStatus.from_ipopt("Solve_Succeeded") is SolverStatus.SUCCEEDED
    assert SolverStatus.from_ipopt("Solved_To_Acceptable_Level").converged
    assert SolverStatus.from_ipopt("Infeasible_Problem_Detected") is SolverStatus.INFEASIBLE
    assert SolverStatus.from_ipopt("Something_New") is SolverStatus.OTHER
    assert not SolverStatus.MAX_ITERATIONS.converged


def test_nominal_tube_inertia_matches_barycentric_rod():
    from synth_cli.kinematics.nominal import NominalLinks, SMOOTHING_M, nominal_delta
    from synth_cli.symbolic import barycentric_to_delta
    chain = examples.planar_rrr().chain()
    rho = ca.DM([0.4, 0.3])  # a2, a3
    links = NominalLinks(mass_per_length_kg_m=3.0, joint_mass_kg=0.0)
    delta = np.asarray(ca.evalf(nominal_delta(chain, rho, 0.0, (0, 0, 0), np.zeros((3, 3)),
                                              links))).ravel()
    # body 1 is a rod from O_1 to O_2 = (a2, 0, 0): m = lambda l, I_C = m l^2 / 12 across
    length = np.hypot(0.4, SMOOTHING_M)
    m = 3.0 * length
    ic = np.diag([0.0, m * 0.4**2 / 12, m * 0.4**2 / 12])
    assert np.allclose(delta[:10], barycentric_to_delta(m, (0.2, 0, 0), ic), atol=1e-12)


def test_trajectory_ik_memo_returns_the_computation_and_copies():
    """`trajectory_ik` keeps its last results per BatchKinematics: a repeated call returns
    exactly what the computation returns, as copies (changing them changes nothing kept),
    and other keypoint values or another problem are computed anew."""
    from synth_cli.kinematics import ik
    from synth_cli.kinematics.problems import cached_problem

    task = load_task(TASKS / "planar_pick_place.yaml")
    traj = build_trajectory(task)
    result = synthesize(examples.planar_rrr(), task, np.random.default_rng(3), trajectory=traj)
    problem, kin, _ = cached_problem(examples.planar_rrr(), task, traj)
    cand = result.candidates[0]
    idx = problem.kp.index
    shift = np.array([c.offset - p.offset for c, p in zip(cand.chain.joints,
                                                          problem.chain.joints)])
    args = (cand.rho_vector, cand.q[idx] + shift, cand.qd[idx], cand.qdd[idx])
    direct = ik._trajectory_ik(problem, kin, *args)
    first = ik.trajectory_ik(problem, kin, *args)
    for a in first:
        a[:] = np.nan  # the memo keeps its own copy
    again = ik.trajectory_ik(problem, kin, *args)
    assert all(np.array_equal(a, b) for a, b in zip(direct, again))
    moved = (args[0], args[1] + 1e-3, args[2], args[3])
    assert not np.array_equal(ik.trajectory_ik(problem, kin, *moved)[0], direct[0])
    calls = []
    real = ik._trajectory_ik
    ik._trajectory_ik = lambda *a: calls.append(a[0]) or real(*a)
    try:
        ik.trajectory_ik(problem, kin, *args)
        assert not calls  # a hit
        other = Loop2Problem(examples.planar_rrr(), task, traj)
        again = ik.trajectory_ik(other, kin, *args)
        assert calls == [other] and all(np.array_equal(a, b) for a, b in zip(direct, again))
    finally:
        ik._trajectory_ik = real
