"""Fast evaluation of a CasADi function over whole trajectories.

`compiled(f)` generates C code for one sample of `f`, appends a loop over samples (OpenMP where
the compiler has it), compiles it with the system C compiler and loads it with ctypes. Inputs
and outputs are numpy arrays bound by pointer: no DM conversion, which costs more than the
arithmetic for large regressor stacks. Outputs are written transposed so that a C-ordered numpy
array of shape (N, rows, cols) is the stack of row-major matrices.

The shared object is cached on disk (`codecache.CodeCache`: checksummed before every load,
bounded, safe with concurrent processes), keyed by a hash of the serialized function, the loop
source, the casadi and synth versions, the compiler, its version and flags (at -O0 also the
`UNCHECKED_OUTPUTS` tag), and the CPU. Without a C compiler
(or with SYNTH_NO_CODEGEN=1) the same interface runs on CasADi's virtual machine.
"""

from __future__ import annotations

import ctypes
import hashlib
import logging
import os
import platform
import re
import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

from .. import __version__
from ..errors import SolveError
from .codecache import CodeCache, default_dir

log = logging.getLogger(__name__)
CFLAGS = ("-O3", "-march=native", "-fPIC", "-shared")
# for functions evaluated a few times per build (regressor stacks of one candidate): gcc -O0
# compiles 2-3x faster and the few evaluations stay in the milliseconds
CFLAGS_QUICK = ("-O0", "-fPIC", "-shared")
# At -O0 the generated function's stores `if (res[i]!=0) res[i][j]=a;` lose their null checks
# (the sample loop below binds every output, so none is null): one basic block instead of one
# per output entry, which gcc -O0 compiles about a third faster for the densified regressor
# stacks (a 6-joint wrench regressor: 2160 outputs); the arithmetic is the same instructions,
# so the values stay the virtual machine's bit for bit (tests/test_compiled.py). Only for a
# source with a single generated function (no calls whose outputs may be null) and not for
# the optimized flags (whose FMA contraction may follow the block structure). Part of the key.
UNCHECKED_OUTPUTS = "unchecked-outputs-1"
_CHECKED_STORE = re.compile(r"if \(res\[(\d+)\]!=0\) (res\[\1\]\[\d+\]=)")

_LOOP = r"""
#include <stdlib.h>
#ifdef _OPENMP
#include <omp.h>
#endif
int synth_loop(long long n, const double** in, const long long* in_stride,
               double** out, const long long* out_stride, int nthreads) {
  int failed = 0;
  casadi_int sz_arg, sz_res, sz_iw, sz_w;
  FNAME_work(&sz_arg, &sz_res, &sz_iw, &sz_w);
  if (nthreads < 1) nthreads = 1;
  #pragma omp parallel num_threads(nthreads) reduction(|:failed)
  {
    const casadi_real** arg = malloc(sizeof(casadi_real*) * (sz_arg > 0 ? sz_arg : 1));
    casadi_real** res = malloc(sizeof(casadi_real*) * (sz_res > 0 ? sz_res : 1));
    casadi_int* iw = malloc(sizeof(casadi_int) * (sz_iw > 0 ? sz_iw : 1));
    casadi_real* w = malloc(sizeof(casadi_real) * (sz_w > 0 ? sz_w : 1));
    long long k;
    int i;
    #pragma omp for schedule(static)
    for (k = 0; k < n; ++k) {
      for (i = 0; i < NIN; ++i) arg[i] = in[i] + k * in_stride[i];
      for (i = 0; i < NOUT; ++i) res[i] = out[i] + k * out_stride[i];
      if (FNAME(arg, res, iw, w, 0)) failed = 1;
    }
    free(arg); free(res); free(iw); free(w);
  }
  return failed;
}
"""


def cache_dir() -> Path:
    return default_dir()


@lru_cache(maxsize=1)
def _compiler() -> str | None:
    if os.environ.get("SYNTH_NO_CODEGEN"):
        return None
    for cc in (os.environ.get("CC"), "gcc", "cc", "clang"):
        if cc and shutil.which(cc):
            return cc
    return None


@lru_cache(maxsize=1)
def _compiler_version() -> str:
    cc = _compiler()
    if cc is None:
        return ""
    try:
        return subprocess.run([cc, "--version"], capture_output=True, text=True,
                              timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return cc


@lru_cache(maxsize=1)
def _openmp_flag() -> tuple[str, ...]:
    cc = _compiler()
    if cc is None:
        return ()
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "t.c"
        src.write_text("#include <omp.h>\nint main(void){return omp_get_max_threads()<1;}\n")
        ok = subprocess.run([cc, "-fopenmp", str(src), "-o", str(Path(tmp) / "t")],
                            capture_output=True).returncode == 0
    return ("-fopenmp",) if ok else ()


@lru_cache(maxsize=1)
def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith(("model name", "flags")):
                return line
    except OSError:
        pass
    return platform.processor() or platform.machine()


def default_threads() -> int:
    try:
        return max(1, int(os.environ.get("SYNTH_THREADS", "1")))
    except ValueError:
        return 1


class TrajectoryFunction:
    """Evaluate `f` over N samples: per-sample inputs are (N, size) arrays, shared ones (size,).

    Every input must be a vector (dense column); outputs come back as (N, rows, cols) arrays
    (or (N, rows) for vector outputs), each the row-major matrix of one sample.
    """

    def __init__(self, f: ca.Function, threads: int | None = None, optimize: bool = True):
        for i in range(f.n_in()):
            if f.size2_in(i) != 1:
                raise ValueError(f"input {f.name_in(i)} of {f.name()} must be a vector")
        self.name = f.name()
        self.in_sizes = [f.numel_in(i) for i in range(f.n_in())]
        self.in_names = [f.name_in(i) for i in range(f.n_in())]
        self.out_shapes = [f.size_out(j) for j in range(f.n_out())]
        self.out_names = [f.name_out(j) for j in range(f.n_out())]
        self.threads = threads or default_threads()
        # transposed dense outputs: column-major (cols x rows) == row-major (rows x cols)
        sx_in = [ca.SX.sym(f.name_in(i), f.size_in(i)) for i in range(f.n_in())]
        sx_out = f(*sx_in)
        sx_out = [sx_out] if not isinstance(sx_out, (list, tuple)) else list(sx_out)
        self.f = ca.Function(f"{f.name()}_T", sx_in, [ca.densify(o.T) for o in sx_out],
                             self.in_names, self.out_names)
        self._lib = _load_or_vm(self.f, CFLAGS if optimize else CFLAGS_QUICK) \
            if _compiler() else None
        self._maps: dict[int, ca.Function] = {}

    @property
    def is_compiled(self) -> bool:
        return self._lib is not None

    def bind(self, args, outs) -> "BoundCall":
        """Bind input and output arrays once; calling the result re-evaluates (no checks)."""
        return BoundCall(self, args, outs)

    def _prepare(self, args):
        """-> (arrays, per-sample flags, N): (N, size) inputs vary per sample, (size,) shared."""
        if len(args) != len(self.in_sizes):
            raise ValueError(f"{self.name}: expected {len(self.in_sizes)} inputs "
                             f"({', '.join(self.in_names)}), got {len(args)}")
        arrays, per_sample, n = [], [], None
        for name, size, a in zip(self.in_names, self.in_sizes, args):
            a = np.ascontiguousarray(a, dtype=np.float64)
            if a.ndim == 2 and a.shape[1] == size:
                if n is not None and a.shape[0] != n:
                    raise ValueError(f"{self.name}: input {name} has {a.shape[0]} samples, "
                                     f"expected {n}")
                n = a.shape[0]
                per_sample.append(True)
            elif a.ndim <= 1 and a.size == size:
                per_sample.append(False)
            else:
                raise ValueError(f"{self.name}: input {name} must have shape (N, {size}) or "
                                 f"({size},), got {a.shape}")
            arrays.append(a)
        return arrays, per_sample, (1 if n is None else n)

    def out_arrays(self, n: int) -> list[np.ndarray]:
        return [np.empty((n, r) if c == 1 else (n, r, c)) for r, c in self.out_shapes]

    def __call__(self, *args, out: list[np.ndarray] | None = None):
        arrays, per_sample, n = self._prepare(args)
        outs = out if out is not None else self.out_arrays(n)
        for o, (r, c) in zip(outs, self.out_shapes):
            if not (o.flags.c_contiguous and o.dtype == np.float64 and o.size == n * r * c):
                raise ValueError(f"{self.name}: output buffer of wrong shape or layout")
        if self._lib is not None:
            self._run_compiled(arrays, per_sample, outs, n)
        else:
            self._run_vm(arrays, per_sample, outs, n)
        return outs[0] if len(outs) == 1 else tuple(outs)

    def _run_compiled(self, arrays, per_sample, outs, n):
        n_in, n_out = len(arrays), len(outs)
        ins = (ctypes.c_void_p * n_in)(*[a.ctypes.data for a in arrays])
        in_stride = (ctypes.c_longlong * n_in)(
            *[s if flag else 0 for s, flag in zip(self.in_sizes, per_sample)])
        outp = (ctypes.c_void_p * n_out)(*[o.ctypes.data for o in outs])
        out_stride = (ctypes.c_longlong * n_out)(*[r * c for r, c in self.out_shapes])
        if self._lib.synth_loop(n, ins, in_stride, outp, out_stride, self.threads):
            raise SolveError(f"{self.name}: evaluation failed")

    def _run_vm(self, arrays, per_sample, outs, n):
        f = self._maps.get(n)
        if f is None:
            f = self._maps[n] = self.f.map(n)
        mats = [a.T if flag else a.reshape(-1, 1) for a, flag in zip(arrays, per_sample)]
        res = f(*mats)
        res = [res] if not isinstance(res, (list, tuple)) else res
        for o, r in zip(outs, res):
            o.reshape(-1)[:] = np.asarray(r.full()).reshape(-1, order="F")


class BoundCall:
    """A compiled trajectory function with its arrays bound once; `rebind` swaps one pointer.

    Removes the per-call argument checks (about 16 us) of `TrajectoryFunction.__call__`, so the
    per-delta baseline pays only the C loop. Falls back to the checked call without a compiler.
    """

    def __init__(self, f, args, outs):
        self.f = f
        self.args = [np.ascontiguousarray(a, dtype=np.float64) for a in args]
        self.outs = list(outs)
        self.n = max([a.shape[0] for a in self.args if a.ndim == 2] or [1])
        lib = f._lib
        self._loop = lib.synth_loop if lib is not None else None
        if self._loop is not None:
            self._ins = (ctypes.c_void_p * len(args))(*[a.ctypes.data for a in self.args])
            self._in_stride = (ctypes.c_longlong * len(args))(
                *[size if a.ndim == 2 else 0 for size, a in zip(f.in_sizes, self.args)])
            self._outp = (ctypes.c_void_p * len(outs))(*[o.ctypes.data for o in self.outs])
            self._out_stride = (ctypes.c_longlong * len(outs))(
                *[r * c for r, c in f.out_shapes])

    def rebind(self, arg: int | None = None, value=None, out: int | None = None, buffer=None):
        """Point input `arg` at `value` and/or output `out` at `buffer` (kept alive by caller)."""
        if arg is not None:
            self.args[arg] = value
            if self._loop is not None:
                self._ins[arg] = value.ctypes.data
        if out is not None:
            self.outs[out] = buffer
            if self._loop is not None:
                self._outp[out] = buffer.ctypes.data

    def __call__(self):
        if self._loop is None:
            self.f(*self.args, out=self.outs)
        elif self._loop(self.n, self._ins, self._in_stride, self._outp, self._out_stride,
                        self.f.threads):
            raise SolveError(f"{self.f.name}: evaluation failed")


def _unchecked(flags) -> bool:
    """Whether `_compile` drops the output null checks (`UNCHECKED_OUTPUTS`) for `flags`."""
    return "-O0" in flags


def unchecked_outputs(source: str) -> str:
    """`source` without the null checks of its scalar output stores, when it has a single
    generated function (else unchanged)."""
    if source.count("static int casadi_f") != 1:
        return source
    return _CHECKED_STORE.sub(r"\2", source)


def _compile(f: ca.Function, name: str, cc: str, flags, so: Path) -> None:
    """C code for `f` plus the sample loop, compiled to the shared object `so`."""
    with tempfile.TemporaryDirectory(dir=so.parent) as tmp:
        gen = ca.CodeGenerator(f"{name}.c", {"with_header": False, "casadi_int": "long long"})
        gen.add(f)
        gen.generate(tmp + os.sep)
        src = Path(tmp) / f"{name}.c"
        loop = _LOOP.replace("FNAME", f.name()).replace("NIN", str(f.n_in())) \
                    .replace("NOUT", str(f.n_out()))
        text = src.read_text()
        src.write_text((unchecked_outputs(text) if _unchecked(flags) else text) + loop)
        # relative names: the object does not depend on the temporary folder
        proc = subprocess.run([cc, *flags, src.name, "-o", "out.so", "-lm"], cwd=tmp,
                              capture_output=True, text=True)
        if proc.returncode != 0:
            raise SolveError(f"compiling {f.name()} failed: {proc.stderr.strip()[:500]}")
        shutil.copyfile(Path(tmp) / "out.so", so)


def library_key(*parts) -> str:
    """SHA-256 of `parts` and of everything else a shared object depends on: the casadi and
    synth versions, the compiler and its version, and the CPU."""
    key = hashlib.sha256()
    for part in (*parts, ca.__version__, __version__, _compiler(), _compiler_version(), _cpu()):
        key.update(str(part).encode())
        key.update(b"\0")
    return key.hexdigest()


def _load(f: ca.Function, cflags=CFLAGS):
    cc = _compiler()
    flags = tuple(cflags) + _openmp_flag()
    key = library_key(f.serialize(), _LOOP, " ".join(flags),
                      *((UNCHECKED_OUTPUTS,) if _unchecked(flags) else ()))
    so = CodeCache(cache_dir()).get(
        f.name(), key, lambda path: _compile(f, f"{f.name()}_{key[:24]}", cc, flags, path))
    lib = ctypes.CDLL(str(so))
    lib.synth_loop.restype = ctypes.c_int
    lib.synth_loop.argtypes = [ctypes.c_longlong, ctypes.c_void_p, ctypes.c_void_p,
                               ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int]
    return lib


_NO_CODE_CACHE: set[Path] = set()  # cache folders a build failed in (warned once per process)


def _load_or_vm(f: ca.Function, cflags):
    """The compiled library, or None (CasADi's virtual machine, slower, same values) when the
    code cannot be built or stored there, e.g. on a full cache disk: one warning per process
    and folder, and the run goes on."""
    folder = cache_dir()
    if folder in _NO_CODE_CACHE:
        return None
    try:
        return _load(f, cflags)
    except (OSError, SolveError) as exc:  # CacheError is an OSError
        _NO_CODE_CACHE.add(folder)
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        log.warning("compiled-code cache %s: cannot build %s (%s); going on with CasADi's "
                    "virtual machine in this process", folder, f.name(), reason[:300])
        return None


def compiled(f: ca.Function, threads: int | None = None,
             optimize: bool = True) -> TrajectoryFunction:
    """optimize=False compiles quickly (-O0) for functions evaluated only a few times."""
    return TrajectoryFunction(f, threads, optimize)
