"""Loop 3's float32 sample passes as compiled loops (the GA's hot path, `evaluate.py`).

The numpy path makes about ten passes over the n x rows x P torque array of a block (the
product, two reductions, the reflected inertia, two more reductions, the clamp, the sum of
squares) and about ten over each tube's N x P stress arrays. Here each is one pass that keeps
the running values in registers:

- `torque_pass`: per joint j, row t, design p, tau = M[j, t] . c[:, p] (the first product
  rounded, then one fma per column: the order of OpenBLAS's sgemm kernels), running max and
  min of tau, then tau + qdd_s[j, t] jr[j, p] (product and sum rounded apart, numpy's
  `tau += qdd_s * jr`), its running max and min, and in row order the sums of max(tau, 0)^2
  and of max(tau, 0) w_s[j, t] (numpy's einsums sum row by row, one rounding per product
  and per sum);
- `stress_pass`: per tube, sample and design the four section-scaled products and
  numpy's von Mises chain of `_von_mises_peak`, operation by operation, and its running max.

Compiled with `-ffp-contract=off` (no other fusing than the explicit fmaf), so the result is
the numpy path's to the last bit where OpenBLAS's sgemm sums that way (it does on the machines
we measured; tests/test_selection_kernel.py compares both paths and a plain reference). Built
once per machine into the compiled-code cache (`symbolic.codecache`); without a C compiler
(or SYNTH_NO_CODEGEN=1, or a failed build) `kernel()` is None and loop 3 stays on numpy.
"""

from __future__ import annotations

import ctypes
import logging
import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)
FLAGS = ("-O3", "-march=native", "-ffp-contract=off", "-fno-math-errno", "-fPIC", "-shared")

SOURCE = r"""
#include <math.h>
#define W 16  /* designs per register block; p is a multiple of W (padded) */
/* one row's products acc (W) into the running values, in row order */
#define ROW_STATS(acc) \
  for (int i = 0; i < W; ++i) { \
    float v = (acc)[i], prod = q * jrj[i]; \
    omax[i] = v > omax[i] ? v : omax[i]; \
    omin[i] = v < omin[i] ? v : omin[i]; \
    v = v + prod; \
    tmax[i] = v > tmax[i] ? v : tmax[i]; \
    tmin[i] = v < tmin[i] ? v : tmin[i]; \
    float pos = v > 0.0f ? v : 0.0f; \
    float sq = pos * pos, pw = pos * wt; \
    ss[i] = ss[i] + sq; \
    en[i] = en[i] + pw; \
  }
/* rows: rows per joint; m (n * rows, nc); c (nc, p); qdd, w (n, rows), w may be NULL;
   jr (n, p); out (6, n, p): max tau, min tau, max tau2, min tau2, sum pos^2, sum pos w. */
void loop3_torque(long long n, long long rows, long long nc, long long p,
                  const float* restrict m, const float* restrict c,
                  const float* restrict qdd, const float* restrict w,
                  const float* restrict jr, float* restrict out) {
  for (long long j = 0; j < n; ++j) {
    for (long long i0 = 0; i0 < p; i0 += W) {
      float omax[W], omin[W], tmax[W], tmin[W], ss[W], en[W], jrj[W];
      for (int i = 0; i < W; ++i) {
        omax[i] = tmax[i] = -INFINITY; omin[i] = tmin[i] = INFINITY; ss[i] = en[i] = 0.0f;
        jrj[i] = jr[j * p + i0 + i];
      }
      for (long long t = 0; t < rows; ++t) {
        const float* restrict row = m + (j * rows + t) * nc;
        const float q = qdd[j * rows + t], wt = w ? w[j * rows + t] : 0.0f;
        float acc[W];
        for (int i = 0; i < W; ++i) acc[i] = row[0] * c[i0 + i];
        for (long long k = 1; k < nc; ++k) {
          const float rk = row[k];
          const float* restrict ck = c + k * p + i0;
          for (int i = 0; i < W; ++i) acc[i] = fmaf(rk, ck[i], acc[i]);
        }
        ROW_STATS(acc)
      }
      for (int i = 0; i < W; ++i) {
        out[j * p + i0 + i] = omax[i]; out[(n + j) * p + i0 + i] = omin[i];
        out[(2 * n + j) * p + i0 + i] = tmax[i]; out[(3 * n + j) * p + i0 + i] = tmin[i];
        out[(4 * n + j) * p + i0 + i] = ss[i]; out[(5 * n + j) * p + i0 + i] = en[i];
      }
    }
  }
}

/* comp (4, k, nc): axial force, torsion, two bending moments; ca, ct, cb (nc, p): c scaled by
   1/A, sqrt(3)/(2 W_b), 1/W_b; best (p): max over samples of sigma^2 + tau^2. */
void loop3_stress(long long k, long long nc, long long p, const float* restrict comp,
                  const float* restrict ca, const float* restrict ct,
                  const float* restrict cb, float* restrict best) {
  for (long long i0 = 0; i0 < p; i0 += W) {
    float top[W];
    for (int i = 0; i < W; ++i) top[i] = -INFINITY;
    for (long long t = 0; t < k; t += 2) {  /* two samples side by side (max: any order) */
      const long long t1 = t + 1 < k ? t + 1 : t;
      float ax[2][W], tq[2][W], ba[2][W], bb[2][W];
      for (int r = 0; r < 2; ++r) {
        const long long s_ = r ? t1 : t;
        const float a0 = comp[s_ * nc], a1 = comp[(k + s_) * nc],
                    a2 = comp[(2 * k + s_) * nc], a3 = comp[(3 * k + s_) * nc];
        for (int i = 0; i < W; ++i) {
          ax[r][i] = a0 * ca[i0 + i]; tq[r][i] = a1 * ct[i0 + i];
          ba[r][i] = a2 * cb[i0 + i]; bb[r][i] = a3 * cb[i0 + i];
        }
      }
      for (long long q = 1; q < nc; ++q) {
        const float *restrict caq = ca + q * p + i0, *restrict ctq = ct + q * p + i0,
                    *restrict cbq = cb + q * p + i0;
        for (int r = 0; r < 2; ++r) {
          const long long s_ = r ? t1 : t;
          const float a0 = comp[s_ * nc + q], a1 = comp[(k + s_) * nc + q],
                      a2 = comp[(2 * k + s_) * nc + q], a3 = comp[(3 * k + s_) * nc + q];
          for (int i = 0; i < W; ++i) {
            ax[r][i] = fmaf(a0, caq[i], ax[r][i]); tq[r][i] = fmaf(a1, ctq[i], tq[r][i]);
            ba[r][i] = fmaf(a2, cbq[i], ba[r][i]); bb[r][i] = fmaf(a3, cbq[i], bb[r][i]);
          }
        }
      }
      for (int r = 0; r < 2; ++r)
        for (int i = 0; i < W; ++i) {
          float a = fabsf(ax[r][i]), x = ba[r][i] * ba[r][i], y = bb[r][i] * bb[r][i], s,
                u = tq[r][i] * tq[r][i];
          x = x + y;
          s = sqrtf(x);
          s = s + a;
          s = s * s;
          s = s + u;
          top[i] = s > top[i] ? s : top[i];
        }
    }
    for (int i = 0; i < W; ++i) best[i0 + i] = top[i];
  }
}
"""
_P = ctypes.c_void_p
_LL = ctypes.c_longlong


def _build(cc: str, so: Path) -> None:
    from ..errors import SolveError

    with tempfile.TemporaryDirectory(dir=so.parent) as tmp:
        (Path(tmp) / "loop3.c").write_text(SOURCE)
        proc = subprocess.run([cc, *FLAGS, "loop3.c", "-o", "out.so", "-lm"], cwd=tmp,
                              capture_output=True, text=True)
        if proc.returncode != 0:
            raise SolveError(f"compiling the loop-3 kernel failed: {proc.stderr.strip()[:500]}")
        shutil.copyfile(Path(tmp) / "out.so", so)


@lru_cache(maxsize=1)
def kernel():
    """The library (its `loop3_torque` and `loop3_stress` typed) or None (no compiler,
    SYNTH_NO_CODEGEN, build failed: logged once)."""
    from ..errors import SolveError
    from ..symbolic.codecache import CodeCache
    from ..symbolic.compiled import _compiler, cache_dir, library_key

    cc = _compiler()
    if cc is None:
        return None
    key = library_key(SOURCE, " ".join(FLAGS))
    try:
        so = CodeCache(cache_dir()).get("loop3", key, lambda path: _build(cc, path))
        lib = ctypes.CDLL(str(so))
    except (OSError, SolveError) as exc:  # CacheError is an OSError
        log.warning("loop-3 kernel not available (%s); using numpy",
                    str(exc).splitlines()[0][:300] if str(exc) else type(exc).__name__)
        return None
    lib.loop3_torque.restype, lib.loop3_torque.argtypes = None, [_LL] * 4 + [_P] * 6
    lib.loop3_stress.restype, lib.loop3_stress.argtypes = None, [_LL] * 3 + [_P] * 5
    return lib


W = 16  # the kernel's register block (designs)


def _padded(a, p_pad):
    """a (rows, P) as float32 C-contiguous with the columns padded by zeros to p_pad."""
    out = np.zeros((a.shape[0], p_pad), dtype=np.float32)
    out[:, :a.shape[1]] = a
    return out


def _f32(a):
    a = np.ascontiguousarray(a, dtype=np.float32)
    return a, a.ctypes.data


def torque_pass(lib, m, c, qdd, w, jr, n, rows):
    """(max tau, min tau, max tau2, min tau2, sum pos^2, sum pos w), each n x P float32, of
    loop 3's torque rows m (n rows x nc) times c (nc x P) (see the module docstring)."""
    p = c.shape[1]
    p_pad = -(-p // W) * W
    out = np.empty((6, n, p_pad), dtype=np.float32)
    (m, pm), (qdd, pq) = _f32(m), _f32(qdd)
    c, jr = _padded(c, p_pad), _padded(jr, p_pad)
    w, pw = _f32(w) if w is not None else (None, None)
    lib.loop3_torque(n, rows, m.shape[1], p_pad, pm, c.ctypes.data, pq, pw, jr.ctypes.data,
                     out.ctypes.data)
    return out[:, :, :p]


def stress_pass(lib, comp, ca, ct, cb):
    """max over samples of (|N|/A + M_b/W_b)^2 + (|T|/W_t)^2 per design (P, float32)."""
    _, k, nc = comp.shape
    p = ca.shape[1]
    p_pad = -(-p // W) * W
    best = np.empty(p_pad, dtype=np.float32)
    comp, p0 = _f32(comp)
    ca, ct, cb = (_padded(x, p_pad) for x in (ca, ct, cb))
    lib.loop3_stress(k, nc, p_pad, p0, ca.ctypes.data, ct.ctypes.data, cb.ctypes.data,
                     best.ctypes.data)
    return best[:p]
