"""The compiled-code cache: a damaged, foreign or unrecorded shared object is detected before it
is loaded and rebuilt with a warning; concurrent builders build once; the folder is bounded.

A damaged entry is loaded in a fresh process (in this one, dlopen would return the library it
loaded earlier from the same path): without the check, that process crashes or computes
garbage."""

from __future__ import annotations

import hashlib
import importlib
import json
import os
import subprocess
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from synth_cli.errors import CacheWarning
from synth_cli.symbolic.codecache import CodeCache, file_sha256

compiled_module = importlib.import_module("synth_cli.symbolic.compiled")
pytestmark = pytest.mark.skipif(compiled_module._compiler() is None, reason="no C compiler")


def _function(k: int = 3) -> ca.Function:
    x, y = ca.SX.sym("x", 4), ca.SX.sym("y", 2)
    out = ca.vertcat(ca.sin(x * y[0]) * ca.cos(y[1]), ca.sumsqr(x) ** k, ca.exp(-x[0] * y[1]))
    return ca.Function(f"probe{k}", [x, y], [out], ["x", "y"], ["out"])


def _inputs():
    rng = np.random.default_rng(3)
    return rng.uniform(-1, 1, (50, 4)), rng.uniform(-1, 1, (50, 2))


def _reference(k: int = 3) -> np.ndarray:
    x, y = _inputs()
    f = _function(k)
    return np.stack([np.asarray(f(x[i], y[i])).ravel() for i in range(len(x))])


EVALUATE = """
import sys, warnings, numpy as np
sys.path.insert(0, {tests!r})
from test_compiled_cache import _function, _inputs
from synth_cli.symbolic import compiled
with warnings.catch_warnings(record=True) as w:
    warnings.simplefilter("always")
    f = compiled(_function({k}))
x, y = _inputs()
np.save({out!r}, f(x, y))
print(sum("compiled-code cache" in str(m.message) for m in w))
"""


def _evaluate_in_fresh_process(cache: Path, out: Path, k: int = 3) -> subprocess.CompletedProcess:
    code = EVALUATE.format(tests=str(Path(__file__).parent), out=str(out), k=k)
    env = dict(os.environ, SYNTH_CACHE_DIR=str(cache))
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          timeout=300)


def _entry(cache: Path, k: int = 3) -> Path:
    (so,) = (cache / "codegen").glob(f"probe{k}_T_*.so")
    return so


def _build(cache: Path, k: int = 3) -> Path:
    proc = _evaluate_in_fresh_process(cache, cache / "first.npy", k)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "0"                       # a clean build: no warning
    np.testing.assert_allclose(np.load(cache / "first.npy"), _reference(k), atol=1e-12)
    return _entry(cache, k)


def _flip_64_bytes(so: Path) -> None:
    data = bytearray(so.read_bytes())
    mid = len(data) // 2
    data[mid:mid + 64] = bytes(b ^ 0xFF for b in data[mid:mid + 64])
    so.write_bytes(bytes(data))


def _assert_rebuilt(cache: Path, so: Path, digest: str, k: int = 3) -> None:
    proc = _evaluate_in_fresh_process(cache, cache / "again.npy", k)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "1"                       # one warning: rebuilt
    assert "rebuilding it" in proc.stderr
    np.testing.assert_allclose(np.load(cache / "again.npy"), _reference(k), atol=1e-12)
    assert file_sha256(so) == digest                        # the same object as before
    assert json.loads(CodeCache.record_path(so).read_text())["sha256"] == digest
    proc = _evaluate_in_fresh_process(cache, cache / "healed.npy", k)
    assert proc.returncode == 0 and proc.stdout.strip() == "0"   # healed: loaded, no warning


def test_flipped_bytes_are_detected_before_loading_and_rebuilt(tmp_path):
    so = _build(tmp_path)
    digest, size = file_sha256(so), so.stat().st_size
    _flip_64_bytes(so)
    assert so.stat().st_size == size and file_sha256(so) != digest
    _assert_rebuilt(tmp_path, so, digest)


def test_truncated_entry_and_missing_record_are_rebuilt(tmp_path):
    so = _build(tmp_path)
    digest = file_sha256(so)
    so.write_bytes(so.read_bytes()[:4096])
    _assert_rebuilt(tmp_path, so, digest)
    CodeCache.record_path(so).unlink()                      # e.g. written by an older synth
    _assert_rebuilt(tmp_path, so, digest)


def test_foreign_entry_is_rebuilt(tmp_path):
    """Another function's shared object with its own (valid) record under this entry's name."""
    so = _build(tmp_path, 3)
    other = _build(tmp_path, 4)
    digest = file_sha256(so)
    so.write_bytes(other.read_bytes())
    CodeCache.record_path(so).write_text(CodeCache.record_path(other).read_text())
    _assert_rebuilt(tmp_path, so, digest, 3)
    # the right key with another object's checksum: a mismatch as well
    record = json.loads(CodeCache.record_path(so).read_text())
    so.write_bytes(other.read_bytes())
    CodeCache.record_path(so).write_text(json.dumps(record))
    _assert_rebuilt(tmp_path, so, digest, 3)


def _concurrent_worker(cache: str) -> tuple[bytes, int]:
    os.environ["SYNTH_CACHE_DIR"] = cache
    calls = []
    real = compiled_module._compile

    def counting(*args):
        calls.append(1)
        real(*args)
    compiled_module._compile = counting
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        f = compiled_module.compiled(_function(5))
    assert not [m for m in w if issubclass(m.category, CacheWarning)]
    x, y = _inputs()
    return f(x, y).tobytes(), len(calls)


def test_concurrent_builders_build_once(tmp_path):
    with ProcessPoolExecutor(3, mp_context=get_context("spawn")) as pool:
        results = list(pool.map(_concurrent_worker, [str(tmp_path)] * 3))
    assert sum(n for _, n in results) == 1                  # one build, the others waited
    assert len({r for r, _ in results}) == 1
    np.testing.assert_allclose(np.frombuffer(results[0][0]).reshape(50, -1), _reference(5),
                               atol=1e-12)
    folder = tmp_path / "codegen"
    assert len(list(folder.glob("*.so"))) == 1 and len(list(folder.glob("*.sha256"))) == 1
    assert not list(folder.glob(".*"))                      # no temporary files left behind


def test_size_bound_evicts_least_recently_used_first(tmp_path):
    cache = CodeCache(tmp_path, max_bytes=10**9)

    def writer(nbytes):
        return lambda path: path.write_bytes(os.urandom(nbytes))
    keys = [hashlib.sha256(bytes([k])).hexdigest() for k in range(5)]
    paths = []
    for k, key in enumerate(keys):
        if k == 3:  # use the first entry again: it becomes the most recently used
            assert cache.get("e", keys[0], writer(1)) == paths[0]
            os.utime(paths[0], (1e9 + 10 * k, 1e9 + 10 * k))
        if k == 4:
            cache.max_bytes = int(4.5 * 10_200)
        paths.append(cache.get("e", key, writer(10_000)))
        os.utime(paths[-1], (1e9 + 10 * k + 1, 1e9 + 10 * k + 1))
    present = [p.exists() for p in paths]
    assert present == [True, False, False, True, True]
    assert sum(s for _, s, _ in cache.entries()) <= cache.max_bytes
    for p, there in zip(paths, present):                   # records go with their objects
        assert CodeCache.record_path(p).exists() == there
    assert cache.check("e", keys[1]) == "absent"


def test_failed_build_leaves_no_entry(tmp_path):
    cache = CodeCache(tmp_path)

    def failing(path):
        path.write_bytes(b"half")
        raise RuntimeError("compiler died")
    with pytest.raises(RuntimeError):
        cache.get("e", "0" * 64, failing)
    assert cache.check("e", "0" * 64) == "absent"
    assert not list(tmp_path.glob(".*"))


_LOOP2_CHILD = """
import sys, warnings, numpy as np
from synth_cli.errors import CacheWarning
from synth_cli.kinematics import examples, kernels
from synth_cli.kinematics.nlp import Loop2Problem
from synth_cli.task import build_trajectory, load_task
task = load_task(sys.argv[1])
problem = Loop2Problem(examples.planar_rrr(), task, build_trajectory(task))
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    loc = kernels.kernels(problem.chain_key, problem._local, "cached")
same = all(loc[k].class_name() != problem._local[k].class_name() for k in kernels.COMPILED)
rng = np.random.default_rng(2)
for name in kernels.COMPILED:
    f = problem._local[name]
    args = [rng.uniform(-1, 1, f.size_in(i)) for i in range(f.n_in())]
    args[5] = problem.task_inputs
    same &= all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in
                zip(f.call(args), loc[name].call(args)))
print(sum(issubclass(w.category, CacheWarning) for w in caught), same)
"""


def test_loop2_entries_damaged_are_rebuilt_and_give_the_virtual_machine_values(tmp_path):
    """Loop 2's entries as a default (`quick`) run writes them for a small chain (keypoint
    g, Jacobian and Hessian at -O0), built here without being loaded, then 64 bytes flipped in
    each: a fresh process rebuilds each one with a warning and computes exactly the virtual
    machine's values; the next process loads them without a warning."""
    from synth_cli.kinematics import examples, kernels
    from synth_cli.kinematics.nlp import Loop2Problem
    from synth_cli.task import build_trajectory, load_task

    task_file = Path(__file__).resolve().parent.parent / "tasks" / "planar_pick_place.yaml"
    task = load_task(task_file)
    problem = Loop2Problem(examples.planar_rrr(), task, build_trajectory(task))
    cache = CodeCache(tmp_path / "codegen")
    flags = kernels.CFLAGS_QUICK
    built = [cache.get(*kernels._entry(problem.chain_key, f, flags),
                       lambda path, f=f: kernels._build(f, path, flags))
             for f in (problem._local[k] for k in kernels.COMPILED)]
    digests = [file_sha256(so) for so in built]
    for so in built:
        _flip_64_bytes(so)
    root = str(Path(__file__).resolve().parent.parent)
    env = dict(os.environ, SYNTH_CACHE_DIR=str(tmp_path),
               PYTHONPATH=os.pathsep.join(filter(None, [root, os.environ.get("PYTHONPATH")])))
    for warned in (f"{len(built)} True", "0 True"):
        proc = subprocess.run([sys.executable, "-c", _LOOP2_CHILD, str(task_file)], env=env,
                              capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.strip() == warned, proc.stderr
    assert [file_sha256(so) for so in built] == digests
