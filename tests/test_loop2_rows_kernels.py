"""Loop 2's compiled clearance-row and separating-plane functions (the NLPs with rows,
`RowFunctions.compiled_rows`): the planes' functions do not depend on the bodies' sizes nor
the safety distance (the radii are an input), compiled they equal CasADi's virtual machine
bit for bit, their entries go through the checksummed compiled-code cache (a damaged one is
rebuilt), and a solve with them gives the same starts, iterations and optima as without."""

from __future__ import annotations

import dataclasses
import importlib
import os
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from synth_cli.kinematics import kernels, synthesize
from synth_cli.kinematics import rowfns as rowfns_module
from synth_cli.kinematics import separation as pl
from synth_cli.kinematics.clearance import nlp_clearance_m
from synth_cli.kinematics.nlp import Loop2Problem
from synth_cli.kinematics.rowfns import PLANES
from synth_cli.kinematics.problems import clear
from synth_cli.structures import enumerate_structures
from synth_cli.symbolic.codecache import CodeCache, file_sha256
from synth_cli.task import build_trajectory, load_task

TASKS = Path(__file__).resolve().parent.parent / "tasks"
compiled_module = importlib.import_module("synth_cli.symbolic.compiled")
needs_cc = pytest.mark.skipif(compiled_module._compiler() is None, reason="no C compiler")


def _structure(name: str):
    task = load_task(TASKS / "scara_cell.yaml")
    return next(s for s in enumerate_structures(task.dof) if s.name == name), task


def _problem(task, name="S4RRPR1"):
    structure, _ = _structure(name)
    return Loop2Problem(structure, task, build_trajectory(task))


def _planes(problem) -> tuple[int, ...]:
    return tuple(j for j, u in enumerate(problem.rowfns.plane_units) if u[0] in PLANES)


def _random_args(f, rng, radii=None):
    args = [rng.uniform(-1.5, 1.5, f.size_in(i)) for i in range(f.n_in())]
    if radii is not None:
        args[3] = np.asarray(radii).ravel()
    return args


def _assert_same(f, c, rng, radii=None, times=5):
    for _ in range(times):
        args = _random_args(f, rng, radii)
        for x, y in zip(f.call(args), c.call(args)):
            x, y = ca.DM(x), ca.DM(y)
            assert x.sparsity() == y.sparsity()
            assert np.asarray(x.nonzeros()).tobytes() == np.asarray(y.nonzeros()).tobytes()


def test_plane_functions_do_not_depend_on_the_body_sizes():
    """Other link and payload radii and another safety distance (the pipeline's rounds 2
    and 3 change the radii) give the same plane functions (serialization: the cache key),
    only their radii input differs; and with that input the rows equal, bit for bit, the
    rows with the radii as numbers."""
    task = load_task(TASKS / "scara_cell.yaml")
    other = dataclasses.replace(
        task, bodies=dataclasses.replace(task.bodies, link_radius_m=0.031,
                                         payload_radius_m=0.042),
        environment=dataclasses.replace(task.environment, safety_distance_m=0.017))
    a, b = _problem(task), _problem(other)
    planes = _planes(a)
    assert len(planes) > 3 and any(a.rowfns.plane_units[j][0] == "box" for j in planes)
    fa, fb = a.rowfns.plane_functions(planes), b.rowfns.plane_functions(planes)
    for name in ("g", "jac", "hess"):
        assert fa[name].serialize() == fb[name].serialize(), name
    assert not np.array_equal(np.asarray(fa["radii"]), np.asarray(fb["radii"]))
    # the rows with numeric radii (as before the radii were an input)
    rc, blk, _, _ = a.rowfns.sx
    w = ca.SX.sym("w", pl.VARIABLES * len(planes))
    units = [a.rowfns.plane_units[j] for j in planes]
    const = ca.Function("g", [rc, blk, w], [pl.plane_rows(
        a.rowfns.ends, units, a.bodies.radii, nlp_clearance_m(a.environment), w)])
    rng = np.random.default_rng(4)
    for _ in range(20):
        args = _random_args(fa["g"], rng, fa["radii"])
        x, y = const(*args[:3]), fa["g"](*args)
        assert np.asarray(x).tobytes() == np.asarray(y).tobytes()


_CHILD = """
import sys, warnings, numpy as np
sys.path.insert(0, sys.argv[2])
from test_loop2_rows_kernels import TASKS, _assert_same, _planes, _problem, _rows
from synth_cli.errors import CacheWarning
from synth_cli.task import load_task
problem = _problem(load_task(TASKS / "scara_cell.yaml"))
planes, rows, rf = _planes(problem)[:5], _rows(problem), problem.rowfns
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    loc_p, loc_c = rf.compiled_rows(None, planes), rf.compiled_rows(rows, None)
vm_p, vm_c = rf.plane_functions(planes), rf.clearance_functions(rows)
rng = np.random.default_rng(8)
assert loc_p["g"] is vm_p["g"] and loc_c["g"] is vm_c["g"]  # g: the VM (derivatives)
kinds = {loc[name].class_name() for loc in (loc_p, loc_c) for name in ("jac", "hess")}
for name in ("jac", "hess"):
    _assert_same(vm_p[name], loc_p[name], rng, vm_p["radii"])
    _assert_same(vm_c[name], loc_c[name], rng)
print(sum(issubclass(w.category, CacheWarning) for w in caught), *sorted(kinds))
"""


def _rows(problem) -> tuple[int, ...]:
    """The clearance rows of a keypoint that are no plane (scara_cell: floor and the
    installation space)."""
    return tuple(int(c) for c in np.flatnonzero(problem.rowfns.plane_unit_of_row < 0))


def _child(tmp_path, mode: str) -> str:
    here = Path(__file__).resolve().parent
    env = dict(os.environ, SYNTH_CACHE_DIR=str(tmp_path), SYNTH_LOOP2_CODEGEN=mode,
               PYTHONPATH=os.pathsep.join(filter(None, [str(here.parent),
                                                        os.environ.get("PYTHONPATH")])))
    proc = subprocess.run([sys.executable, "-c", _CHILD, "", str(here)], env=env,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


@needs_cc
def test_compiled_rows_equal_the_virtual_machine_and_use_the_cache(tmp_path):
    """The planes' and the clearance rows' Jacobian and Hessian compiled (`compile`: -O0, into
    the compiled-code cache; `quick` only loads them) return the virtual machine's values bit for bit, in a process
    that compiles them and in one that loads them; another problem of the same chain with
    other radii (rounds 2 and 3) uses the same plane entries; damaged entries (64 bytes
    flipped) are rebuilt with a CacheWarning, never loaded (in a fresh process: this one
    would get the library it loaded before from dlopen), and give the same values."""
    assert _child(tmp_path, "quick") == "0 SXFunction"  # `quick` does not compile them
    codegen = tmp_path / "codegen"
    assert not list(codegen.glob("*.so"))
    assert _child(tmp_path, "compile") == "0 External"
    entries = sorted(codegen.glob("*.so"))
    assert sorted(p.name.rsplit("_", 1)[0] for p in entries) == [
        "S4RRPR1_kp_clear_hess_quick", "S4RRPR1_kp_clear_jac_quick",
        "S4RRPR1_kp_plane_hess_quick", "S4RRPR1_kp_plane_jac_quick"]
    task = load_task(TASKS / "scara_cell.yaml")
    problem = _problem(dataclasses.replace(task, bodies=dataclasses.replace(
        task.bodies, link_radius_m=0.025)))
    cache, fns = CodeCache(codegen), problem.rowfns.plane_functions(_planes(problem)[:5])
    for name in ("jac", "hess"):  # present and intact (not loaded here: damaged below)
        entry = kernels._entry(problem.chain_key, fns[name], kernels.CFLAGS_QUICK)
        assert cache.check(*entry) is None and cache.path(*entry) in entries
    digests = [file_sha256(so) for so in entries]
    for so in entries:
        data = bytearray(so.read_bytes())
        mid = len(data) // 2
        data[mid:mid + 64] = bytes(b ^ 0xFF for b in data[mid:mid + 64])
        so.write_bytes(bytes(data))
    assert _child(tmp_path, "cached") == "4 External"
    assert [file_sha256(so) for so in entries] == digests
    assert _child(tmp_path, "quick") == "0 External"  # `quick` loads them


@needs_cc
@pytest.mark.slow
def test_solve_with_compiled_rows_equals_the_virtual_machine(tmp_path, monkeypatch):
    """scara_cell S4RRPR1 (separating planes of pairs of bodies and of the crate, floor and
    installation-space rows): the same starts, iterations, objectives and joint paths with
    the rows' functions compiled as in CasADi's virtual machine."""
    monkeypatch.setenv("SYNTH_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("SYNTH_LOOP2_CODEGEN", "compile")
    structure, task = _structure("S4RRPR1")
    traj = build_trajectory(task)
    out = {}
    for compiled in (False, True):
        monkeypatch.setattr(rowfns_module, "COMPILE_ROWS", compiled)
        clear()
        out[compiled] = synthesize(structure, task, np.random.default_rng(3), trajectory=traj)
    clear()
    assert list((tmp_path / "codegen").glob("*kp_plane_hess*.so"))
    off, on = out[False], out[True]
    assert [(s.status, s.iterations, s.objective) for s in off.starts] == \
        [(s.status, s.iterations, s.objective) for s in on.starts]
    assert [c.objectives for c in off.candidates] == [c.objectives for c in on.candidates]
    assert all(np.array_equal(a.q, b.q) for a, b in zip(off.candidates, on.candidates))
