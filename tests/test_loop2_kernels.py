"""Loop 2's compiled keypoint functions: they depend on the chain (and on which task quantities
are zero) only (a changed trajectory, payload, gravity, objective weights or joint limits keep
their serialization, hence their cache key), compiled they equal CasADi's virtual machine bit for bit, and a solve with them gives the
same starts, iterations and optima as without; `synth prepare` fills the cache once."""

from __future__ import annotations

import dataclasses
import importlib
import shutil
from pathlib import Path

import numpy as np
import pytest

from synth_cli.kinematics import examples, kernels, synthesize
from synth_cli.kinematics.nlp import Loop2Problem
from synth_cli.kinematics.problems import cached_problem, clear
from synth_cli.symbolic.codecache import CodeCache
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"
compiled_module = importlib.import_module("synth_cli.symbolic.compiled")
needs_cc = pytest.mark.skipif(compiled_module._compiler() is None, reason="no C compiler")


def _task(name="planar_pick_place.yaml"):
    return load_task(TASKS / name)


def _other_task(task):
    """The same chains, every nonzero quantity that loop 2's keypoint functions read changed
    (zeros stay zeros: they are structural zeros of the functions)."""
    pay, obj, jl = task.payload, task.objective, task.joint_limits
    return dataclasses.replace(
        task, gravity_m_s2=tuple(1.02 * g for g in task.gravity_m_s2),
        payload=dataclasses.replace(pay, mass_kg=1.5 * pay.mass_kg,
                                    com_m=tuple(1.5 * c for c in pay.com_m)),
        objective=dataclasses.replace(obj, effort=0.7 * obj.effort,
                                      joint_velocity=0.7 * obj.joint_velocity,
                                      condition=0.7 * obj.condition,
                                      effort_reference_nm=0.7 * obj.effort_reference_nm),
        conditioning=dataclasses.replace(task.conditioning, characteristic_length_m=0.3),
        joint_limits=dataclasses.replace(jl, revolute_rad=tuple(1.1 * v for v in
                                                                jl.revolute_rad)),
        n_samples=task.n_samples + 37)


@pytest.mark.parametrize("case", [("planar_pick_place.yaml", examples.planar_rrr),
                                  ("handling_3t3r.yaml", examples.industrial_6r)])
def test_keypoint_functions_depend_on_the_chain_only(case):
    task_file, make = case
    task = _task(task_file)
    other = _other_task(task)
    a = Loop2Problem(make(), task, build_trajectory(task))
    b = Loop2Problem(make(), other, build_trajectory(other))
    assert not np.array_equal(a.task_inputs, b.task_inputs)
    assert not np.array_equal(a.keypoint_data, b.keypoint_data)
    for name in ("g", "jac", "f", "hess", "terms"):
        assert a._local[name].serialize() == b._local[name].serialize(), name


def _assert_bit_equal(problem, compiled, seed: int) -> None:
    """Every compiled keypoint function is compiled code and returns exactly the virtual
    machine's values on 5 random inputs (random sign and task inputs)."""
    rng = np.random.default_rng(seed)
    for name in kernels.COMPILED:
        f, c = problem._local[name], compiled[name]
        assert c is not f and c.class_name() != f.class_name()
        for _ in range(5):
            args = [rng.uniform(-1.5, 1.5, f.size_in(i)) for i in range(f.n_in())]
            args[3] = np.array([rng.choice([-1.0, 1.0])])            # sign
            args[5] = problem.task_inputs * rng.uniform(0.5, 1.5, problem.task_inputs.size)
            for x, y in zip(f.call(args), c.call(args)):
                assert np.array_equal(np.asarray(x.nonzeros()), np.asarray(y.nonzeros()))


@needs_cc
def test_compiled_kernels_equal_the_virtual_machine_bit_for_bit(tmp_path):
    task = _task("scara_pick_place.yaml")
    problem = Loop2Problem(examples.scara_rrpr(), task, build_trajectory(task))
    local = problem._local
    compiled = kernels.kernels("scara", local, "compile", CodeCache(tmp_path))
    _assert_bit_equal(problem, compiled, 11)
    # in the cache: the next process only loads them
    assert all(c.name() for c in kernels.kernels("scara", local, "cached",
                                                 CodeCache(tmp_path)).values())
    assert kernels.compile_kernels("scara", local, CodeCache(tmp_path)) == 0.0


@needs_cc
def test_quick_mode_compiles_at_O0_bit_for_bit_and_prefers_O1(tmp_path):
    """The default `quick` compiles every chain (also the small 2T1R and 3T1R ones) at -O0,
    equal to the virtual machine bit for bit; `cached` never compiles, and an -O1 entry
    (synth prepare) is used before -O0."""
    task = _task("scara_pick_place.yaml")
    problem = Loop2Problem(examples.scara_rrpr(), task, build_trajectory(task))
    local, cache = problem._local, CodeCache(tmp_path)
    out = kernels.kernels("scara", local, "cached", cache)
    assert all(out[k] is local[k] for k in local) and not list(tmp_path.glob("*.so"))
    quick = kernels.kernels("scara", local, "quick", cache)
    assert sorted(p.name.split("_")[2] for p in tmp_path.glob("scara_*.so")) == \
        ["g", "hess", "jac"]
    assert all("_quick_" in p.name for p in tmp_path.glob("scara_*.so"))
    _assert_bit_equal(problem, quick, 5)
    # `cached` now loads the -O0 entries; after an -O1 build every mode loads -O1
    loaded = kernels.kernels("scara", local, "cached", cache)
    assert all(loaded[k].class_name() == quick[k].class_name() for k in kernels.COMPILED)
    picked = []
    real_get = cache.get
    cache.get = lambda entry, key, build: picked.append(entry) or real_get(entry, key, build)
    kernels.kernels("scara", local, "quick", cache)
    assert picked == ["scara_kp_g_quick", "scara_kp_jac_quick", "scara_kp_hess_quick"]
    for name in kernels.COMPILED:  # an -O1 entry as `synth prepare` writes it (a copy of
        # the -O0 object: only which entry is picked matters here)
        quick_so = real_get(*kernels._entry("scara", local[name], kernels.CFLAGS_QUICK), None)
        real_get(*kernels._entry("scara", local[name]),
                 lambda path, src=quick_so: shutil.copyfile(src, path))
    picked.clear()
    kernels.kernels("scara", local, "cached", cache)
    assert picked == ["scara_kp_g", "scara_kp_jac", "scara_kp_hess"]


@needs_cc
def test_solve_with_compiled_kernels_equals_the_virtual_machine(tmp_path, monkeypatch):
    monkeypatch.setenv("SYNTH_CACHE_DIR", str(tmp_path))
    task = _task()
    traj = build_trajectory(task)
    out = {}
    for how in ("off", "compile"):
        monkeypatch.setenv("SYNTH_LOOP2_CODEGEN", how)
        clear()
        out[how] = synthesize(examples.planar_rrr(), task, np.random.default_rng(3),
                              trajectory=traj)
    # the compiled g stands in the solvers' g; nlpsol never evaluates its (finite-difference)
    # derivatives: jac_g and hess_lag are given
    problem = cached_problem(examples.planar_rrr(), task, traj)[0]
    assert problem._kernels["g"].class_name() == "External" and problem._solver_g
    stats = problem.nlp_free[0].stats()
    assert stats["n_call_nlp_g"] > 0 and stats["n_call_nlp_grad"] == 0
    clear()
    assert list((tmp_path / "codegen").glob("*kp_hess*.so"))
    off, on = out["off"], out["compile"]
    assert [(s.status, s.iterations, s.objective) for s in off.starts] == \
        [(s.status, s.iterations, s.objective) for s in on.starts]
    assert [c.objectives for c in off.candidates] == [c.objectives for c in on.candidates]
    assert np.array_equal(off.candidates[0].q, on.candidates[0].q)


def test_bad_mode_is_one_clear_error(monkeypatch):
    from synth_cli.errors import ConfigError

    monkeypatch.setenv("SYNTH_LOOP2_CODEGEN", "sometimes")
    with pytest.raises(ConfigError, match="SYNTH_LOOP2_CODEGEN"):
        kernels.mode()


@needs_cc
def test_prepare_command_compiles_once(tmp_path, monkeypatch):
    from click.testing import CliRunner

    from synth_cli.cli.main import cli

    monkeypatch.setenv("SYNTH_CACHE_DIR", str(tmp_path))
    args = ["prepare", str(TASKS / "planar_pick_place.yaml"), "--workers", "1",
            "--structures", "S3RRR1"]
    first = CliRunner().invoke(cli, args)
    assert first.exit_code == 0, first.output
    assert "S3RRR1: compiled" in first.output
    again = CliRunner().invoke(cli, args)
    assert again.exit_code == 0 and "S3RRR1: cached" in again.output
    assert len(list((tmp_path / "codegen").glob("S3RRR1_kp_*.so"))) == 3


@needs_cc
def test_unbuildable_kernel_falls_back_to_the_virtual_machine(tmp_path, monkeypatch):
    task = _task()
    problem = Loop2Problem(examples.planar_rrr(), task, build_trajectory(task))

    def broken(f, so, flags=None):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(kernels, "_build", broken)
    out = kernels.kernels("planar", problem._local, "compile", CodeCache(tmp_path))
    assert all(out[k] is problem._local[k] for k in problem._local)


def test_structure_without_screened_start_builds_no_nlp(tmp_path, monkeypatch):
    """The NLP (and in `quick` mode its compile) is built when the first start needs it: a
    structure for which no sampled design passes the screening (the planar RRR with links of
    at most 1 cm) builds neither; with reachable links the same call builds and compiles."""

    monkeypatch.setenv("SYNTH_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("SYNTH_LOOP2_CODEGEN", "quick")
    base = _task()
    short = dataclasses.replace(base, link_lengths=dataclasses.replace(
        base.link_lengths, a_m=(-0.01, 0.01), d_m=(-0.01, 0.01)))
    for task, reachable in ((short, False), (base, True)):
        traj = build_trajectory(task)
        clear()
        result = synthesize(examples.planar_rrr(), task, np.random.default_rng(3),
                            trajectory=traj)
        problem = cached_problem(examples.planar_rrr(), task, traj)[0]
        assert bool(result.starts) == reachable and ("nlp_free" in problem.__dict__) == reachable
        assert bool(list(tmp_path.rglob("*kp_hess_quick*.so"))) == reachable
        if not reachable:
            assert not result.feasible and "no start among" in result.reason
    clear()
