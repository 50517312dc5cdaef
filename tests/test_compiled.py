"""The compiled trajectory evaluator against CasADi's own evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from synth_cli.robots import reference_chain, reference_delta
from synth_cli.symbolic import build_model, compiled
import importlib

compiled_module = importlib.import_module("synth_cli.symbolic.compiled")


@pytest.fixture(scope="module")
def lwr():
    chain = reference_chain("lwr")
    return build_model(chain), np.array(chain.rho_vector()), reference_delta("lwr")


def _trajectory(n_samples, n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-2, 2, (3, n_samples, n))


def test_compiled_matches_casadi(lwr):
    model, rho, delta = lwr
    q, qd, qdd = _trajectory(50, 7)
    g = np.array([0.1, 0.2, -9.8])
    f = compiled(model.regressor)
    phi = f(q, qd, qdd, rho, g)
    assert phi.shape == (50, 7, 70)
    for k in (0, 17, 49):
        ref = np.array(model.regressor(q[k], qd[k], qdd[k], rho, g))
        np.testing.assert_allclose(phi[k], ref, rtol=0, atol=1e-13 * np.abs(ref).max())
    tau = compiled(model.invdyn)(q, qd, qdd, rho, g, delta)
    np.testing.assert_allclose(tau, phi @ delta, atol=1e-11)


def test_per_sample_and_shared_inputs(lwr):
    model, rho, delta = lwr
    q, qd, qdd = _trajectory(20, 7, 1)
    gs = np.tile([0.0, 0.0, -9.81], (20, 1))
    f = compiled(model.invdyn)
    np.testing.assert_array_equal(f(q, qd, qdd, rho, gs, delta),
                                  f(q, qd, qdd, rho, gs[0], delta))
    with pytest.raises(ValueError):
        f(q, qd[:10], qdd, rho, gs, delta)


def test_threads_and_vm_fallback_agree(lwr, monkeypatch):
    model, rho, delta = lwr
    q, qd, qdd = _trajectory(101, 7, 2)
    g = np.array([0.0, 0.0, -9.81])
    one = compiled(model.regressor, threads=1)(q, qd, qdd, rho, g)
    two = compiled(model.regressor, threads=2)(q, qd, qdd, rho, g)
    np.testing.assert_array_equal(one, two)
    monkeypatch.setattr(compiled_module, "_compiler", lambda: None)
    vm = compiled_module.TrajectoryFunction(model.regressor)
    assert not vm.is_compiled
    np.testing.assert_allclose(vm(q, qd, qdd, rho, g), one, atol=1e-12)


def test_cache_is_reused(lwr, tmp_path, monkeypatch):
    model, rho, _ = lwr
    monkeypatch.setenv("SYNTH_CACHE_DIR", str(tmp_path))
    compiled(model.jacobian)
    files = sorted(p.name for p in (tmp_path / "codegen").glob("*.so"))
    assert len(files) == 1
    compiled(model.jacobian)
    assert sorted(p.name for p in (tmp_path / "codegen").glob("*.so")) == files


def test_quick_build_without_output_checks_equals_the_vm_bit_for_bit(lwr, tmp_path,
                                                                     monkeypatch):
    """-O0 builds (regressor stacks) drop the null checks of the output stores: the generated
    source loses every check, a source with more than one generated function keeps them, and
    the compiled values equal the virtual machine's bit for bit (the cached stacks stay
    the same)."""
    import casadi as ca

    model, rho, _ = lwr
    monkeypatch.setenv("SYNTH_CACHE_DIR", str(tmp_path))
    f = model.wrench_regressor
    gen = ca.CodeGenerator("w.c", {"with_header": False})
    gen.add(f)
    source = gen.dump()
    assert source.count("if (res[0]!=0) res[0][") > 1000
    assert "if (res[" not in compiled_module.unchecked_outputs(source)
    gen.add(model.jacobian)  # two functions: unchanged
    assert compiled_module.unchecked_outputs(gen.dump()) == gen.dump()
    q, qd, qdd = _trajectory(64, 7, 3)
    g = np.array([0.3, -0.2, -9.8])
    quick = compiled(f, optimize=False)
    assert quick.is_compiled
    fast = quick(q, qd, qdd, rho, g)
    vm = quick.out_arrays(64)
    quick._run_vm(*quick._prepare((q, qd, qdd, rho, g))[:2], vm, 64)
    assert np.array_equal(fast, vm[0]) and np.count_nonzero(fast) > 0
    assert ["wrench_regressor" in p.name for p in (tmp_path / "codegen").glob("*.so")] == [True]
