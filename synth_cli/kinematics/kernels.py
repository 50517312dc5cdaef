"""Loop 2's big per-keypoint functions (the constraints g, their Jacobian and the Lagrangian's
Hessian of one keypoint), compiled once per chain and reused by every run and task.

The keypoint functions depend on the chain only (`Loop2Problem.task_inputs` carries the task;
quantities that are zero stay structural zeros, so tasks with other zeros - gravity not along
z, a payload offset where there was none, a weight switched on - get their own functions),
so their shared objects live in the compiled-code cache (`symbolic.codecache`: checksummed
before every load, bounded, one builder per entry), keyed by the serialized function, the
flags, the casadi, synth and compiler versions and the CPU. gcc -O1 makes them 10-13x faster
than CasADi's virtual machine (../shared/reference/loop2-compiled.md); `-ffp-contract=off` and
no `-march=native` keep every operation as the virtual machine does it, so the results are the
same bit for bit (tested) and a run gives the same answers with a cold or a warm cache.

`SYNTH_LOOP2_CODEGEN` chooses what a run does with a chain whose functions are not in the
cache: `quick` (default) compiles them at gcc -O0 before the structure's NLP is built (the
6-joint 3T3R chains: 1-3 s of gcc, 2.5-3x faster than the virtual machine, which loop 2 of a
feasible 3T3R structure with bodies repays within the same run; the 2T1R and 3T1R chains: about
0.3 s, which their loop 2 repays within the same run as well, docs/performance.md "Loop 2 of
the small chains"), so a rerun is compiled; `cached` never compiles; `compile` compiles what
is missing at -O1 (as `synth prepare`: 5-18 s of gcc per 6-joint chain, 5-13x faster; no
faster than -O0 for the small chains); `off` never uses compiled code. Every mode but `off`
uses what is in the cache, -O1 before -O0. All flag sets give the virtual machine's values
bit for bit, so the mode and the cache's state change the time only.

The NLPs with clearance rows or separating planes have their own row functions, one set per
set of rows (`RowFunctions.compiled_rows`); `ROWS_BUILD` says in which modes a missing one is
compiled: in `compile` only (at -O0), as the few milliseconds they save per plane-NLP iteration
do not repay their gcc within a run (docs/performance.md "Issue 12 and 15: the NLPs with
rows"); every mode but `off` loads those in the cache.
"""

from __future__ import annotations

import logging
import os
import subprocess
import tempfile
import time
from pathlib import Path

import casadi as ca

from ..errors import ConfigError, SolveError
from ..symbolic.codecache import CodeCache
from ..symbolic.compiled import _compiler, library_key

log = logging.getLogger(__name__)
MODES = ("quick", "cached", "compile", "off")
CFLAGS = ("-O1", "-ffp-contract=off", "-fPIC", "-shared")
CFLAGS_QUICK = ("-O0", "-ffp-contract=off", "-fPIC", "-shared")
COMPILED = ("g", "jac", "hess")
# compiled functions that stand in an NLP's g (`Loop2Problem._nlpsol`): nlpsol builds the
# gradient of the Lagrangian from g (and never evaluates it: jac_g and hess_lag are given);
# a compiled function has no derivatives, so these get finite differences to be buildable
STAND_IN = ("g",)


def mode() -> str:
    value = os.environ.get("SYNTH_LOOP2_CODEGEN", "quick").strip().lower() or "quick"
    if value not in MODES:
        raise ConfigError(f"SYNTH_LOOP2_CODEGEN: {value!r} is not one of {', '.join(MODES)}")
    return value


def _entry(prefix: str, f: ca.Function, flags=CFLAGS, serialized: str | None = None
           ) -> tuple[str, str]:
    """(cache entry name, key) of a keypoint function compiled with `flags` (`serialized`:
    f.serialize(), when the caller has it already)."""
    name = f"{prefix}_{f.name()}" + ("" if flags == CFLAGS else "_quick")
    return name, library_key(serialized if serialized is not None else f.serialize(),
                             "external", " ".join(flags))


def _build(f: ca.Function, so: Path, flags=CFLAGS) -> None:
    cc = _compiler()
    with tempfile.TemporaryDirectory(dir=so.parent) as tmp:
        gen = ca.CodeGenerator(f"{f.name()}.c", {"with_header": False})
        gen.add(f)
        gen.generate(tmp + os.sep)
        proc = subprocess.run([cc, *flags, f"{f.name()}.c", "-o", "out.so", "-lm"], cwd=tmp,
                              capture_output=True, text=True)
        if proc.returncode != 0:
            raise SolveError(f"compiling {f.name()} failed: {proc.stderr.strip()[:500]}")
        os.replace(Path(tmp) / "out.so", so)


def compile_kernels(prefix: str, local: dict[str, ca.Function],
                    cache: CodeCache | None = None) -> float:
    """Compile the missing (or bad) entries of `local` now; -> CPU seconds spent (gcc's)."""
    cache = cache or CodeCache()
    spent = 0.0
    for name in COMPILED:
        entry, key = _entry(prefix, local[name])
        if cache.check(entry, key) is None:
            continue
        t0 = _children_cpu()
        cache.get(entry, key, lambda so, f=local[name]: _build(f, so))
        spent += _children_cpu() - t0
    return spent


def _children_cpu() -> float:
    t = os.times()
    return t.children_user + t.children_system


BUILD = {"quick": CFLAGS_QUICK, "compile": CFLAGS}  # per mode: the flags of a missing entry
# the same for the NLPs' clearance-row and separating-plane functions (see the module
# docstring): 0.2-0.5 s of gcc per set at -O0 (-O1: 2-3x that, no faster)
ROWS_BUILD = {"compile": CFLAGS_QUICK}


def kernels(prefix: str, local: dict[str, ca.Function], how: str | None = None,
            cache: CodeCache | None = None, names: tuple[str, ...] = COMPILED,
            build: dict[str, tuple[str, ...]] = BUILD) -> dict[str, ca.Function]:
    """`local` with its functions `names` (default: the Jacobian and the Hessian) replaced by
    their compiled versions where the mode allows (see the module docstring); same inputs and
    outputs. `build`: per mode the flags with which a missing entry is compiled (a mode not
    in it only loads entries)."""
    how = how or mode()
    if how == "off" or _compiler() is None:
        return local
    cache = cache or CodeCache()
    build_flags = build.get(how)
    out = dict(local)
    for name in names:
        f = local[name]
        serialized = f.serialize()  # once: megabytes for a 6-joint chain
        entries = {flags: _entry(prefix, f, flags, serialized) for flags in (CFLAGS, CFLAGS_QUICK)}
        present = [flags for flags, e in entries.items() if cache.check(*e) != "absent"]
        flags = present[0] if present else build_flags
        if flags is None:
            continue
        entry, key = entries[flags]
        t0 = time.perf_counter()
        try:
            so = cache.get(entry, key, lambda path, f=f, flags=flags: _build(f, path, flags))
        except (OSError, SolveError) as exc:  # e.g. a full cache disk: the VM, same values
            log.warning("%s: cannot build compiled %s (%s); using CasADi's virtual machine",
                        prefix, f.name(), str(exc).splitlines()[0][:300] if str(exc) else exc)
            continue
        out[name] = ca.external(f.name(), str(so),
                                {"enable_fd": True} if name in STAND_IN else {})
        log.debug("%s: compiled %s (%s) in %.2f s", prefix, name, flags[0],
                  time.perf_counter() - t0)
    return out
