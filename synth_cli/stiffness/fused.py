"""The gear part of `ToolDeflection.worst` as one compiled pass (the loop-3 hot path).

Per sample t of a block, joint j and design p the kernel reads the joint torque x (a row of
loop 3's torque product, by index), maps it through the gear curve (`curve.twist_into`: the
same operations in the same order), accumulates the tool error J_v(t) dq onto the link part
already in `dx` (and, with the payload, phi(x) - phi(x - tau_payload) onto `pl`), and keeps
the running maxima of |dx|^2 and |pl|^2 per design. numpy needs nine passes over N x n x P
for the curve (twice with the payload), a batched product and an einsum for the same.

Compiled with `-ffp-contract=off` and explicit fma() in the J(t) sums (the order OpenBLAS's
kernels use: the first product rounded, then one fma per joint), so the result is the numpy
path's to the last bit where numpy's matmul sums that way (tests/test_stiffness_fused.py
checks it against the numpy path). Built once per machine into the compiled-code cache
(`symbolic.codecache`); without a C compiler (or SYNTH_NO_CODEGEN=1, or a failed build)
`kernel()` is None and `worst` stays on numpy.
"""

from __future__ import annotations

import ctypes
from functools import lru_cache

import numpy as np


_TEMPLATE = r"""
/* k samples, n joints, p designs; x: rows of p values, flat (k, n): the row of sample t,
   joint j; jv (k, 3, n); tp (k, n) or NULL; coef (5, n, p): T1, T2, 1/K1 - 1/K2,
   1/K2 - 1/K3, 1/K3; dx, pl (k, 3, p) in/out; best, best_pl (p): running maxima of |dx|^2,
   |pl|^2; work: 6 p values. fma(c, q, 0) = c q rounded once, as OpenBLAS's first product. */
void NAME(long long k, long long n, long long p, const REAL* restrict x,
          const long long* restrict flat, const REAL* restrict jv, const REAL* restrict tp,
          const REAL* restrict coef, REAL* restrict dx, REAL* restrict pl,
          REAL* restrict best, REAL* restrict best_pl, REAL* restrict work) {
  REAL* restrict g = work;          /* 3 rows of J phi(x) */
  REAL* restrict h = work + 3 * p;  /* 3 rows of J (phi(x) - phi(x - tp)) */
  for (long long t = 0; t < k; ++t) {
    const REAL* J = jv + t * 3 * n;
    for (long long i = 0; i < 6 * p; ++i) work[i] = 0;
    for (long long j = 0; j < n; ++j) {
      const REAL* restrict xr = x + flat[t * n + j] * p;
      const REAL *restrict a1 = coef + j * p, *restrict a2 = coef + (n + j) * p,
                 *restrict e1 = coef + (2 * n + j) * p, *restrict e2 = coef + (3 * n + j) * p,
                 *restrict e3 = coef + (4 * n + j) * p;
      const REAL c0 = J[j], c1 = J[n + j], c2 = J[2 * n + j];
      if (!tp) {
        #pragma GCC ivdep
        for (long long i = 0; i < p; ++i) {
          REAL v = xr[i], q;
          CURVE(v, q)
          g[i] = FMA(c0, q, g[i]);
          g[p + i] = FMA(c1, q, g[p + i]);
          g[2 * p + i] = FMA(c2, q, g[2 * p + i]);
        }
      } else {
        const REAL s = tp[t * n + j];
        #pragma GCC ivdep
        for (long long i = 0; i < p; ++i) {
          REAL v = xr[i], q, r, v2 = v - s;
          CURVE(v, q)
          CURVE(v2, r)
          g[i] = FMA(c0, q, g[i]);
          g[p + i] = FMA(c1, q, g[p + i]);
          g[2 * p + i] = FMA(c2, q, g[2 * p + i]);
          r = q - r;
          h[i] = FMA(c0, r, h[i]);
          h[p + i] = FMA(c1, r, h[p + i]);
          h[2 * p + i] = FMA(c2, r, h[2 * p + i]);
        }
      }
    }
    for (int pass = 0; pass < (tp ? 2 : 1); ++pass) {
      REAL* restrict d = (pass ? pl : dx) + t * 3 * p;
      const REAL* restrict e = pass ? h : g;
      REAL* restrict top = pass ? best_pl : best;
      for (long long i = 0; i < p; ++i) {
        REAL a = d[i] - e[i], b = d[p + i] - e[p + i], c = d[2 * p + i] - e[2 * p + i];
        d[i] = a;
        d[p + i] = b;
        d[2 * p + i] = c;
        REAL s = a * a + b * b + c * c;
        top[i] = s > top[i] ? s : top[i];
      }
    }
  }
}
"""
# the curve of `curve.twist_into`, operation by operation (np.minimum(v, T1) is v < T1 ? v : T1)
_CURVE = r"""
#define CURVE(v, q) { REAL u_, w_; \
  u_ = v < a1[i] ? v : a1[i]; u_ = u_ > -a1[i] ? u_ : -a1[i]; u_ = u_ * e1[i]; \
  w_ = v < a2[i] ? v : a2[i]; w_ = w_ > -a2[i] ? w_ : -a2[i]; w_ = w_ * e2[i]; \
  u_ = u_ + w_; w_ = v * e3[i]; q = u_ + w_; }
"""
SOURCE = "#include <math.h>\n" + _CURVE + "".join(
    "#define REAL %s\n#define FMA %s\n%s#undef REAL\n#undef FMA\n"
    % (real, fma, _TEMPLATE.replace("NAME", name))
    for name, real, fma in (("tool_worst_f64", "double", "fma"),
                            ("tool_worst_f32", "float", "fmaf")))
_ARGS = [ctypes.c_longlong] * 3 + [ctypes.c_void_p] * 10


@lru_cache(maxsize=1)
def kernel():
    """{numpy dtype: ctypes function} or None (no compiler, SYNTH_NO_CODEGEN, build failed:
    logged once; `symbolic.clibrary`)."""
    from ..symbolic.clibrary import c_library

    lib = c_library("tool_worst", SOURCE, "tool-deflection kernel")
    if lib is None:
        return None
    out = {}
    for dt, name in ((np.dtype(np.float64), "tool_worst_f64"),
                     (np.dtype(np.float32), "tool_worst_f32")):
        fn = getattr(lib, name)
        fn.restype, fn.argtypes = None, _ARGS
        out[dt] = fn
    return out


def _ptr(a):
    return None if a is None else a.ctypes.data


def gear_pass(fn, x, flat, jv, tp, coef, dx, pl, best, best_pl, work):
    """One call of the kernel on a block (every array C-contiguous of the kernel's dtype;
    flat int64; tp, pl, best_pl None without the payload)."""
    k, n = flat.shape
    fn(k, n, best.shape[0], _ptr(x), _ptr(flat), _ptr(jv), _ptr(tp), _ptr(coef), _ptr(dx),
       _ptr(pl), _ptr(best), _ptr(best_pl), _ptr(work))
