"""Loop 2 across the pipeline's rounds: per-joint nominal links as NLP parameters (placed as
loop 3 places drives and tubes), the cached NLP equals a fresh build, warm starts."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from synth_cli.chain import Placement
from synth_cli.dof import TaskDoF
from synth_cli.errors import ConfigError
from synth_cli.kinematics import NominalLinks, SolverStatus, examples, synthesize
from synth_cli.kinematics import nlp, problems
from synth_cli.kinematics.nominal import SMOOTHING_M, nominal_delta
from synth_cli.selection.geometry import link_geometry, point_mass_column, tube_columns
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _same(a, b):
    """Two KinematicResults are identical: candidates, joint trajectories, start records."""
    assert a.status == b.status and a.reason == b.reason
    assert [(s.status, s.iterations, s.objective, s.det_sign) for s in a.starts] == \
        [(s.status, s.iterations, s.objective, s.det_sign) for s in b.starts]
    assert len(a.candidates) == len(b.candidates)
    for x, y in zip(a.candidates, b.candidates):
        assert x.rho == y.rho and x.objectives == y.objectives
        assert x.chain.joints == y.chain.joints
        assert np.array_equal(x.q, y.q) and np.array_equal(x.qd, y.qd)
        assert np.array_equal(x.qdd, y.qdd)


@pytest.fixture(scope="module")
def scara():
    task = load_task(TASKS / "scara_pick_place.yaml")
    return task, build_trajectory(task)


@pytest.fixture(scope="module")
def planar():
    task = load_task(TASKS / "planar_pick_place.yaml")
    return task, build_trajectory(task)


# -- the nominal model is loop 3's placement ---------------------------------------------------
def test_nominal_delta_places_drives_and_tubes_like_loop3():
    """Per-joint drive masses and tube densities, with shifted prismatic travel windows, against
    loop 3's own geometry (FK of the candidate's chain at q = 0) and its point-mass and tube
    columns (thin tube: R = r = 0)."""
    structure = examples.scara_rrpr()  # joint 3 prismatic, between two revolute joints
    chain = structure.chain(ee=Placement(x=0.07, z=0.02))
    n = chain.n
    rho = np.array([0.31, -0.22])
    shift = np.array([0.4, -0.3, 0.17, 0.9])  # centre - mid, moved into the offsets
    cand = dataclasses.replace(chain, joints=tuple(
        dataclasses.replace(j, offset=j.offset + s) for j, s in zip(chain.joints, shift)))
    lam = (1.5, 2.5, 0.7, 3.0)
    drive = (9.0, 1.2, 0.8, 0.4)  # the first is on the base and must not appear
    delta2 = np.asarray(ca.evalf(nominal_delta(chain, ca.DM(rho), 0.0, (0, 0, 0),
                                               np.zeros((3, 3)), NominalLinks(lam, drive),
                                               travel_shift=ca.DM(shift)))).ravel()
    geo = link_geometry(cand, rho)
    delta3 = np.zeros(10 * n)
    for j in range(1, n):  # drive of joint j+1 (1-based) at O_{j+1}, on link j
        delta3[10 * (j - 1):10 * j] += drive[j] * point_mass_column(geo.joint_pos[j])
    for i in range(n):
        mass = lam[i] * np.sqrt(np.sum(geo.tube_end[i] ** 2) + SMOOTHING_M**2)
        if np.linalg.norm(geo.tube_end[i]) > 0:
            delta3[10 * i:10 * i + 10] += mass * tube_columns(geo.tube_end[i])[0]
        else:  # link 3 (O_3 = O_4): loop 3 has no tube, loop 2's smoothed rod a point mass
            delta3[10 * i + 9] += mass
    assert abs(geo.tube_end[1][2] - 0.17) < 1e-12  # the shifted travel of joint 3 matters
    assert np.allclose(delta2, delta3, rtol=1e-12, atol=1e-12)


def test_nominal_links_float_and_tuple_agree_and_wrong_length_is_a_config_error():
    chain = examples.planar_rrr().chain(ee=Placement(x=0.1))
    rho = ca.DM([0.4, 0.3])
    args = (0.5, (0.01, 0, 0), np.eye(3) * 1e-3)
    a = ca.evalf(nominal_delta(chain, rho, *args, NominalLinks(2.0, 0.7)))
    b = ca.evalf(nominal_delta(chain, rho, *args, NominalLinks((2.0,) * 3, (5.0, 0.7, 0.7))))
    assert np.array_equal(np.asarray(a), np.asarray(b))
    c = ca.evalf(nominal_delta(chain, rho, *args, NominalLinks((2.0, 2.0, 2.1), 0.7)))
    assert not np.allclose(np.asarray(a)[20:], np.asarray(c)[20:])  # body 3 only
    assert np.array_equal(np.asarray(a)[:20], np.asarray(c)[:20])
    with pytest.raises(ConfigError, match="joint_mass_kg"):
        NominalLinks(4.0, (0.5, 0.5)).vector(3)


# -- the cached NLP -----------------------------------------------------------------------------
def test_cached_problem_solves_equal_a_fresh_build(planar):
    task, traj = planar
    s = examples.planar_rrr()
    links, other = NominalLinks((3.0, 2.0, 1.0), (0.0, 1.0, 0.8)), NominalLinks(6.0, 2.0)
    problems.clear()
    fresh = synthesize(s, task, np.random.default_rng(3), trajectory=traj, links=links)
    assert fresh.build_time_s > 0
    synthesize(s, task, np.random.default_rng(4), trajectory=traj, links=other)
    cached = synthesize(s, task, np.random.default_rng(3), trajectory=traj, links=links)
    assert cached.build_time_s == 0.0  # a hit
    _same(fresh, cached)
    # the links are parameters: other links give other optima from the same starts
    moved = synthesize(s, task, np.random.default_rng(3), trajectory=traj, links=other)
    assert moved.candidates[0].objectives.total != fresh.candidates[0].objectives.total
    # warm starts: on a fresh build (its warm solver built anew) and on the cached one
    warm_c = synthesize(s, task, None, trajectory=traj, links=other,
                        warm_start=fresh.candidates)
    problems.clear()
    warm_f = synthesize(s, task, None, trajectory=traj, links=other,
                        warm_start=fresh.candidates)
    _same(warm_c, warm_f)


def test_problem_key_follows_what_loop2_reads(planar):
    task, traj = planar
    s = examples.planar_rrr()
    key = problems.problem_key(s, task, traj)
    renamed = dataclasses.replace(task, name="other", seed=99, source=None)
    assert problems.problem_key(s, renamed, traj) == key
    heavier = dataclasses.replace(task, payload=dataclasses.replace(task.payload, mass_kg=2.0))
    assert problems.problem_key(s, heavier, traj) != key
    shorter = dataclasses.replace(traj, t_s=traj.t_s * 0.5)
    assert problems.problem_key(s, task, shorter) != key


def test_a_round_with_other_body_sizes_adopts_the_nlp_and_solves_like_a_fresh_build(planar):
    """Rounds 2 and 3 change the bodies' sizes: the new problem takes over the previous one's
    NLP without clearance rows, keypoint functions and kinematics (`Loop2Problem.adopt`), and
    gives exactly what a fresh build of that problem gives (warm and cold starts)."""
    task, traj = planar
    s = examples.planar_rrr()
    sized = dataclasses.replace(task, bodies=dataclasses.replace(
        task.bodies, sizes_m=(("link1", 0.035, 0.0), ("link2", 0.03, 0.0))))
    assert problems.problem_key(s, sized, traj) != problems.problem_key(s, task, traj)
    assert problems.problem_key(s, sized, traj, bodies=False) == \
        problems.problem_key(s, task, traj, bodies=False)
    links = NominalLinks((3.0, 2.0, 1.0), (0.0, 1.0, 0.8))
    problems.clear()
    first = synthesize(s, task, np.random.default_rng(3), trajectory=traj)
    p1, k1, _ = problems.cached_problem(s, task, traj)
    adopted = [synthesize(s, sized, None, trajectory=traj, links=links,
                          warm_start=first.candidates),
               synthesize(s, sized, np.random.default_rng(5), trajectory=traj, links=links)]
    p2, k2, _ = problems.cached_problem(s, sized, traj)
    assert p2 is not p1 and p2.rowfns.n_clearance == p1.rowfns.n_clearance > 0
    assert p2.nlp_free is p1.nlp_free and p2._local is p1._local and k2 is k1
    assert p2.bodies.bodies != p1.bodies.bodies  # its own clearance rows
    problems.clear()
    fresh = [synthesize(s, sized, None, trajectory=traj, links=links,
                        warm_start=first.candidates)]
    problems.clear()
    fresh.append(synthesize(s, sized, np.random.default_rng(5), trajectory=traj, links=links))
    p3, _, _ = problems.cached_problem(s, sized, traj)
    assert p3.nlp_free is not p1.nlp_free
    for a, b in zip(adopted, fresh):
        _same(a, b)


# -- warm starts --------------------------------------------------------------------------------
def test_warm_start_with_unchanged_links_returns_the_same_designs(scara):
    """The start is rebuilt from the candidate alone (rho, keypoint q in the problem's joint
    coordinates via the offsets, centres, sign): IPOPT stops at once at the same optimum."""
    task, traj = scara
    s = examples.scara_rrpr()
    first = synthesize(s, task, np.random.default_rng(2), trajectory=traj)
    again = synthesize(s, task, None, trajectory=traj, warm_start=first.candidates)
    assert len(again.starts) == len(first.candidates)
    assert all(st.iterations <= 10 for st in again.starts), [st.iterations for st in again.starts]
    for a, b in zip(first.candidates, again.candidates):
        assert abs(a.objectives.total - b.objectives.total) < 1e-6 * a.objectives.total
        assert np.allclose(a.rho_vector, b.rho_vector, atol=1e-4)
        assert np.allclose([j.offset for j in a.chain.joints],
                           [j.offset for j in b.chain.joints], atol=1e-4)
        assert np.abs(a.q - b.q).max() < 1e-3


@pytest.mark.parametrize("which", ["scara", "planar"])
def test_round_two_warm_start_matches_a_cold_multistart_with_fewer_iterations(which, scara,
                                                                              planar):
    task, traj = scara if which == "scara" else planar
    s = examples.scara_rrpr() if which == "scara" else examples.planar_rrr()
    n = len(s.joints)
    first = synthesize(s, task, np.random.default_rng(7), trajectory=traj)
    # round 2: the selected drives and tubes, a little heavier or lighter per joint
    links = NominalLinks(tuple(4.0 * np.linspace(1.1, 0.8, n)),
                         tuple(0.5 * np.linspace(1.3, 0.9, n)))
    warm = synthesize(s, task, np.random.default_rng(8), trajectory=traj, links=links,
                      warm_start=first.candidates)
    cold = synthesize(s, task, np.random.default_rng(8), trajectory=traj, links=links)
    assert warm.feasible and cold.feasible
    assert len(warm.starts) == len(first.candidates)  # no random multistart
    best_w, best_c = warm.candidates[0].objectives.total, cold.candidates[0].objectives.total
    assert best_w <= best_c * (1 + 1e-4) + 1e-9, (best_w, best_c)
    assert best_w != first.candidates[0].objectives.total  # the links did change the problem
    it_w, it_c = (sum(st.iterations for st in r.starts) for r in (warm, cold))
    assert it_w < it_c / 2, (it_w, it_c)
    # the same inputs give the same result
    _same(warm, synthesize(s, task, np.random.default_rng(9), trajectory=traj, links=links,
                           warm_start=first.candidates))


def test_warm_start_that_fails_falls_back_to_the_seeded_multistart(planar):
    task, traj = planar
    s = examples.planar_rrr()
    first = synthesize(s, task, np.random.default_rng(1), trajectory=traj)
    broken = dataclasses.replace(first.candidates[0], q=np.full_like(first.candidates[0].q,
                                                                     np.nan))
    fell = synthesize(s, task, np.random.default_rng(5), trajectory=traj, warm_start=(broken,))
    cold = synthesize(s, task, np.random.default_rng(5), trajectory=traj)
    assert not fell.starts[0].status.converged
    assert fell.starts[0].status is not SolverStatus.SUCCEEDED
    assert fell.starts[1:] and len(fell.starts) == len(cold.starts) + 1
    for a, b in zip(fell.candidates, cold.candidates):
        assert a.rho == b.rho and a.objectives == b.objectives
        assert np.array_equal(a.q, b.q)


def test_warm_ipopt_options_reach_the_warm_solver_and_keep_the_optimum(planar, monkeypatch):
    """`nlp.WARM_IPOPT` of 2T1R (mu_init 1e-6) against the options before (mu_init 1e-4, still
    those of 3T1R and 3T3R) in round 2: the warm solver is built with them (fewer IPOPT iterations, as
    docs/performance.md "Issue 15: IPOPT options of loop 2" measured), and the optimum of each
    warm start is the same."""
    task, traj = planar
    s = examples.planar_rrr()
    n = len(s.joints)
    first = synthesize(s, task, np.random.default_rng(7), trajectory=traj)
    links = NominalLinks(tuple(4.0 * np.linspace(1.1, 0.8, n)),
                         tuple(0.5 * np.linspace(1.3, 0.9, n)))
    assert nlp.WARM_IPOPT[TaskDoF.SCHOENFLIES] == nlp.WARM_IPOPT_BEFORE
    assert nlp.WARM_IPOPT[TaskDoF.GENERAL] == nlp.WARM_IPOPT_BEFORE
    swept = nlp.WARM_IPOPT[TaskDoF.PLANAR]
    assert swept["ipopt.mu_init"] < nlp.WARM_IPOPT_BEFORE["ipopt.mu_init"]
    runs = {}
    for name, options in (("before", dict.fromkeys(TaskDoF, nlp.WARM_IPOPT_BEFORE)),
                          ("swept", nlp.WARM_IPOPT)):
        monkeypatch.setattr(nlp, "WARM_IPOPT", options)
        problems.clear()  # the solvers are built with the options in place
        runs[name] = synthesize(s, task, np.random.default_rng(8), trajectory=traj,
                                links=links, warm_start=first.candidates)
    problems.clear()
    before, swept = runs["before"], runs["swept"]
    assert len(before.starts) == len(swept.starts) == len(first.candidates)
    it_b, it_s = (sum(st.iterations for st in r.starts) for r in (before, swept))
    assert it_s < it_b, (it_s, it_b)
    for a, b in zip(before.starts, swept.starts):
        assert a.status.converged and b.status.converged
        assert abs(a.objective - b.objective) <= 1e-6 * abs(a.objective), (a, b)
    assert [c.objectives.total for c in before.candidates] == pytest.approx(
        [c.objectives.total for c in swept.candidates], rel=1e-6)
