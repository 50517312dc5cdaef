"""Regressor stacks: torques and wrenches equal direct inverse dynamics; the HDF5 cache is keyed,
identical across processes, rebuilds corrupted entries and survives a writer killed mid-write."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import h5py
import numpy as np
import pytest

from chains import random_chain, random_delta
from loop3_cases import sine_trajectory
from synth_cli.regressors import CacheWarning, RegressorCache, regressor_stack, stack_key
from synth_cli.robots import reference_chain, reference_delta
from synth_cli.symbolic import build_model, compiled

G = np.array([0.0, 0.0, -9.81])


def _case(name="scara", n_samples=120):
    chain = reference_chain(name)
    t, q, qd, qdd = sine_trajectory(chain.n, n_samples, 0.8, phase=np.arange(chain.n))
    return chain, np.array(chain.rho_vector()), t, q, qd, qdd


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("robot", ["lwr", "scara"])
def test_stack_torques_and_wrenches_equal_direct_dynamics(robot):
    chain, rho, t, q, qd, qdd = _case(robot, 200)
    stack = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=False)
    model = build_model(chain)
    delta = reference_delta(robot)
    tau = compiled(model.invdyn)(q, qd, qdd, rho, G, delta)
    assert _rel(stack.torques(delta), tau) <= 1e-9
    w = compiled(model.wrench)(q, qd, qdd, rho, G, delta)
    assert _rel(stack.wrenches(delta), w) <= 1e-9
    many = np.column_stack([delta, 2 * delta])                 # several designs at once
    assert _rel(stack.torques(many)[..., 1], 2 * tau) <= 1e-9


def test_random_chain_with_prismatic_joints_and_tilted_gravity():
    rng = np.random.default_rng(7)
    chain, rho = random_chain(rng, 5)
    t, q, qd, qdd = sine_trajectory(chain.n, 100, 0.7, phase=rng.uniform(0, 6, chain.n))
    g = np.array([1.0, -2.0, -9.5])
    stack = regressor_stack(chain, rho, q, qd, qdd, g, t, cache=False)
    delta = random_delta(rng, chain.n)
    tau = compiled(build_model(chain).invdyn)(q, qd, qdd, rho, g, delta)
    assert _rel(stack.torques(delta), tau) <= 1e-9


def test_key_depends_on_everything_that_determines_the_stack():
    chain, rho, t, q, qd, qdd = _case()
    key = stack_key(chain, rho, q, qd, qdd, G, t)
    assert key == stack_key(chain, rho.copy(), q.copy(), qd, qdd, list(G), t)
    q2 = q.copy()
    q2[17, 1] += 1e-12
    others = [stack_key(chain, rho * 1.01, q, qd, qdd, G, t),
              stack_key(chain, rho, q2, qd, qdd, G, t),
              stack_key(chain, rho, q, qd, qdd, [0, 0, -9.80], t),
              stack_key(chain, rho, q, qd, qdd, G, t + 1),
              stack_key(chain, rho, q, qd, qdd, G, t, wrenches=False),
              stack_key(reference_chain("industrial"), [0.4, 0.025, 0.455, 0.035, 0.42, 0.08],
                        *sine_trajectory(6, 120, 0.8)[1:], G)]
    assert len({key, *others}) == len(others) + 1


def test_cache_hit_returns_identical_arrays(tmp_path):
    chain, rho, t, q, qd, qdd = _case()
    first = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path)
    again = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path)
    assert not first.from_cache and again.from_cache
    for name in ("phi_beta", "phi_wrench", "K", "q", "rho"):
        a = getattr(first, name) if name != "K" else first.base.K
        b = getattr(again, name) if name != "K" else again.base.K
        assert np.array_equal(a, b)
    assert again.base.independent == first.base.independent
    assert again.base.names == first.base.names
    assert again.phi_wrench.tobytes() == first.phi_wrench.tobytes()    # -0.0 included
    with h5py.File(RegressorCache(tmp_path).path(first.key)) as f:
        assert "phi_wrench" not in f                                   # stored sparse
        columns = f["phi_wrench_columns"][()]
        assert 0 < columns.size < first.phi_wrench[0].size
        dropped = np.setdiff1d(np.arange(first.phi_wrench[0].size), columns)
        flat = first.phi_wrench.reshape(first.phi_wrench.shape[0], -1)
        assert (flat[:, dropped].view(np.uint64) == 0).all()             # only +0.0 dropped


def test_sparse_wrench_storage_keeps_every_bit():
    from synth_cli.regressors.cache import dense, sparse_columns

    rng = np.random.default_rng(3)
    phi = rng.normal(size=(50, 6, 10))
    phi[:, 1, :] = 0.0                      # a structural zero row
    phi[:, 2, 3] = -0.0                     # -0.0 at every sample is not dropped
    phi[::2, 4, 5] = 0.0                    # zero at some samples only
    phi[7, 0, 0] = np.nan
    parts = sparse_columns(phi)
    assert parts["phi_wrench_columns"].size == 60 - 10
    back = dense(parts["phi_wrench_shape"], parts["phi_wrench_columns"],
                 parts["phi_wrench_values"])
    assert back.shape == phi.shape and back.dtype == phi.dtype
    assert back.tobytes() == phi.tobytes()
    zero = sparse_columns(np.zeros((4, 6, 10)))
    assert zero["phi_wrench_columns"].size == 0
    assert dense(zero["phi_wrench_shape"], zero["phi_wrench_columns"],
                 zero["phi_wrench_values"]).tobytes() == np.zeros((4, 6, 10)).tobytes()


def test_stack_without_wrenches_is_cached(tmp_path):
    chain, rho, t, q, qd, qdd = _case()
    first = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path, wrenches=False)
    again = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path, wrenches=False)
    assert again.from_cache and again.phi_wrench is None and first.phi_wrench is None
    assert np.array_equal(again.phi_beta, first.phi_beta)


def _digest_in_worker(cache_dir: str) -> tuple[str, bool]:
    chain, rho, t, q, qd, qdd = _case()
    s = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=cache_dir)
    h = hashlib.sha256(s.phi_beta.tobytes() + s.phi_wrench.tobytes() + s.base.K.tobytes())
    return h.hexdigest(), s.from_cache


def test_identical_across_concurrent_processes(tmp_path):
    with ProcessPoolExecutor(3, mp_context=get_context("spawn")) as pool:
        results = list(pool.map(_digest_in_worker, [str(tmp_path)] * 3))
    mine, hit = _digest_in_worker(str(tmp_path))
    assert hit                                       # the workers left a valid entry
    assert {d for d, _ in results} == {mine}
    assert not list(tmp_path.rglob("*.tmp"))         # no temporary files left behind


def _corrupt_bytes(path: Path):
    data = bytearray(path.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 4096] = os.urandom(4096)
    path.write_bytes(bytes(data))


def _change_value(path: Path):
    with h5py.File(path, "r+") as f:
        f["phi_beta"][3, 0, 0] += 1.0


def _change_wrench_value(path: Path):
    with h5py.File(path, "r+") as f:
        f["phi_wrench_values"][5, 2] += 1e-9


def _change_wrench_columns(path: Path):
    with h5py.File(path, "r+") as f:
        f["phi_wrench_columns"][0] += 1


def _change_key(path: Path):
    with h5py.File(path, "r+") as f:
        f.attrs["key"] = "0" * 64


def _truncate(path: Path):
    path.write_bytes(path.read_bytes()[:1000])


@pytest.mark.parametrize("damage", [_corrupt_bytes, _change_value, _change_wrench_value,
                                    _change_wrench_columns, _change_key, _truncate])
def test_corrupted_entry_is_rebuilt_with_a_warning(tmp_path, damage):
    chain, rho, t, q, qd, qdd = _case()
    fresh = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path)
    path = RegressorCache(tmp_path).path(fresh.key)
    damage(path)
    with pytest.warns(CacheWarning):
        rebuilt = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path)
    assert not rebuilt.from_cache
    assert np.array_equal(rebuilt.phi_beta, fresh.phi_beta)
    assert np.array_equal(rebuilt.phi_wrench, fresh.phi_wrench)
    healed = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path)
    assert healed.from_cache and np.array_equal(healed.phi_beta, fresh.phi_beta)


KILLED_WRITER = """
import os, sys, time
sys.path.insert(0, {tests!r})
import synth_cli.regressors.cache as cache
real = cache.RegressorCache._write
def slow_write(tmp, stack):
    real(tmp, stack)
    print("written", flush=True)
    time.sleep(60)                       # killed here: the complete temporary file exists
cache.RegressorCache._write = staticmethod(slow_write)
from test_regressor_cache import _case, G
chain, rho, t, q, qd, qdd = _case()
cache.regressor_stack(chain, rho, q, qd, qdd, G, t, cache={cache!r})
"""


def test_writer_killed_mid_write_leaves_no_entry(tmp_path):
    code = KILLED_WRITER.format(tests=str(Path(__file__).parent), cache=str(tmp_path))
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "written"
        assert list(tmp_path.rglob("*.tmp"))
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    chain, rho, t, q, qd, qdd = _case()
    key = stack_key(chain, rho, q, qd, qdd, G, t)
    assert not RegressorCache(tmp_path).path(key).exists()
    s = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path)
    assert not s.from_cache
    assert regressor_stack(chain, rho, q, qd, qdd, G, t, cache=tmp_path).from_cache


def test_joint_offsets_share_one_compiled_function():
    """Candidates of one structure differ in their joint offsets: the stack moves them into q,
    equals direct inverse dynamics of the offset chain, and reuses one compiled function."""
    from dataclasses import replace as dc_replace

    from synth_cli.regressors import stack as stack_module
    from synth_cli.robots import reference_chain, reference_delta
    from synth_cli.symbolic import build_model, compiled

    base_chain = reference_chain("industrial")
    rng = np.random.default_rng(5)
    delta = reference_delta("industrial")
    q, qd, qdd = rng.uniform(-1, 1, (3, 50, 6))
    g = np.array([0.0, 0.3, -9.8])
    before = stack_module._wrench_function.cache_info().currsize
    for k in range(3):
        joints = tuple(dc_replace(j, offset=float(rng.uniform(-1, 1))) for j in base_chain.joints)
        chain = dc_replace(base_chain, joints=joints)
        rho = np.array(chain.rho_vector())
        st = stack_module.compute_stack(chain, rho, q, qd, qdd, g)
        model = build_model(chain)
        tau = compiled(model.invdyn)(q, qd, qdd, rho, g, delta)
        np.testing.assert_allclose(st.torques(delta), tau, atol=1e-9 * np.abs(tau).max())
        w = compiled(model.wrench)(q, qd, qdd, rho, g, delta)
        np.testing.assert_allclose(st.wrenches(delta), w, atol=1e-9 * np.abs(w).max())
    assert stack_module._wrench_function.cache_info().currsize <= before + 1


def test_cache_size_is_bounded_least_recently_used_first(tmp_path):
    import os

    from synth_cli.regressors import RegressorCache, regressor_stack
    from synth_cli.robots import reference_chain

    chain = reference_chain("scara")
    rho = np.array(chain.rho_vector())
    rng = np.random.default_rng(0)
    q, qd, qdd = rng.uniform(-1, 1, (3, 200, 4))
    g = np.array([0.0, 0.0, -9.81])
    cache = RegressorCache(tmp_path, max_bytes=10**12)
    first = regressor_stack(chain, rho, q, qd, qdd, g, cache=cache)
    size = cache.path(first.key).stat().st_size
    cache.max_bytes = int(3.5 * size)
    keys = [first.key]
    for k in range(1, 5):
        if k == 3:  # use the first entry again: it becomes the most recently used
            os.utime(cache.path(first.key), (1e9 + 10 * k, 1e9 + 10 * k))
            assert regressor_stack(chain, rho, q, qd, qdd, g, cache=cache).from_cache
        st = regressor_stack(chain, rho * (1 + 0.1 * k), q, qd, qdd, g, cache=cache)
        os.utime(cache.path(st.key), (1e9 + 10 * k + 1, 1e9 + 10 * k + 1))
        keys.append(st.key)
    present = [cache.path(k).exists() for k in keys]
    total = sum(cache.path(k).stat().st_size for k, p in zip(keys, present) if p)
    assert total <= cache.max_bytes
    assert present[0] and present[-1] and not present[1]


def _write_dense_entry(cache: RegressorCache, stack):
    """An entry as synth wrote it before the sparse layout (dense LZF phi_wrench)."""
    from synth_cli.regressors import cache as module

    names = module._LAYOUTS[module.FORMAT]
    arrays = {**module._stack_arrays(stack), "phi_wrench": stack.phi_wrench}
    path = cache.path(stack.key)
    path.parent.mkdir(parents=True, exist_ok=True)
    with h5py.File(path, "w") as f:
        f.attrs["format"] = module.FORMAT
        f.attrs["key"] = stack.key
        f.attrs["names"] = np.array(stack.base.names, dtype=h5py.string_dtype())
        for name in names:
            a = arrays[name]
            if name in ("phi_beta", "phi_wrench", "q", "qd", "qdd") and a.size > 1024:
                f.create_dataset(name, data=a, chunks=(min(a.shape[0], 128),) + a.shape[1:],
                                 compression="lzf", shuffle=True)
            else:
                f.create_dataset(name, data=a)
        f.attrs["checksum"] = module._checksum(stack.key, arrays, names)
    return path


def test_entries_of_the_dense_layout_are_still_hits(tmp_path):
    chain, rho, t, q, qd, qdd = _case()
    fresh = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=False)
    cache = RegressorCache(tmp_path)
    path = _write_dense_entry(cache, fresh)
    hit = regressor_stack(chain, rho, q, qd, qdd, G, t, cache=cache)
    assert hit.from_cache
    assert hit.phi_wrench.tobytes() == fresh.phi_wrench.tobytes()
    assert hit.phi_beta.tobytes() == fresh.phi_beta.tobytes()
    _change_value(path)                                 # a damaged one is still rebuilt
    with pytest.warns(CacheWarning):
        assert not regressor_stack(chain, rho, q, qd, qdd, G, t, cache=cache).from_cache
    with h5py.File(path) as f:                          # and rewritten sparse
        assert "phi_wrench" not in f and f.attrs["format"].endswith("-sparse")
