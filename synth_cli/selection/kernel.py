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
from functools import lru_cache

import numpy as np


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
/* Joint j has nmov[j] moving rows, then nrest[j] rest rows (the + copies), each with the
   ncol[j] columns of c listed in cols that are not zero in its rows: m holds them row by
   row, joint after joint; qdd and w (may be NULL) one value per row; c (nc, p); jr (n, p);
   out (6, n, p): max tau, min tau, max tau2, min tau2, sum pos^2, sum pos w; buf: the
   largest nrest times W floats. The - copies of the rest rows are the exact negations of
   the + copies and come after them; the zero rows that pad the numpy array change nothing. */
void loop3_torque(long long n, long long p, const long long* restrict nmov,
                  const long long* restrict nrest, const long long* restrict ncol,
                  const long long* restrict cols, const float* restrict m,
                  const float* restrict c, const float* restrict qdd,
                  const float* restrict w, const float* restrict jr, float* restrict out,
                  float* restrict buf) {
  const float* restrict mj = m;
  const float* restrict qj = qdd;
  const float* restrict wj = w;
  const long long* restrict cj = cols;
  for (long long j = 0; j < n; ++j) {
    const long long k = nmov[j], r = nrest[j], nc = ncol[j];
    for (long long i0 = 0; i0 < p; i0 += W) {
      float omax[W], omin[W], tmax[W], tmin[W], ss[W], en[W], jrj[W], acc[W];
      for (int i = 0; i < W; ++i) {
        omax[i] = tmax[i] = -INFINITY; omin[i] = tmin[i] = INFINITY; ss[i] = en[i] = 0.0f;
        jrj[i] = jr[j * p + i0 + i];
      }
      for (long long t = 0; t < k + r; ++t) {
        const float* restrict row = mj + t * nc;
        const float q = qj[t], wt = wj ? wj[t] : 0.0f;
        for (int i = 0; i < W; ++i) acc[i] = 0.0f;
        for (long long a = 0; a < nc; ++a) {
          const float ra = row[a];
          const float* restrict ca = c + cj[a] * p + i0;
          for (int i = 0; i < W; ++i) acc[i] = fmaf(ra, ca[i], acc[i]);
        }
        if (t >= k)
          for (int i = 0; i < W; ++i) buf[(t - k) * W + i] = acc[i];
        ROW_STATS(acc)
      }
      for (long long t = 0; t < r; ++t) {
        const float q = -qj[k + t], wt = 0.0f;
        for (int i = 0; i < W; ++i) acc[i] = -buf[t * W + i];
        ROW_STATS(acc)
      }
      for (int i = 0; i < W; ++i) {
        out[j * p + i0 + i] = omax[i]; out[(n + j) * p + i0 + i] = omin[i];
        out[(2 * n + j) * p + i0 + i] = tmax[i]; out[(3 * n + j) * p + i0 + i] = tmin[i];
        out[(4 * n + j) * p + i0 + i] = ss[i]; out[(5 * n + j) * p + i0 + i] = en[i];
      }
    }
    mj += (k + r) * nc;
    qj += k + r;
    if (wj) wj += k + r;
    cj += nc;
  }
}

/* top = max(top, (|a| + sqrt(b^2 + c^2))^2 + t^2), numpy's chain of _von_mises_peak */
static void von_mises_max(const float* restrict a, const float* restrict t,
                          const float* restrict b, const float* restrict c,
                          float* restrict top) {
  for (int i = 0; i < W; ++i) {
    float x = b[i] * b[i], y = c[i] * c[i], s, u = t[i] * t[i];
    x = x + y;
    s = sqrtf(x);
    s = s + fabsf(a[i]);
    s = s * s;
    s = s + u;
    top[i] = s > top[i] ? s : top[i];
  }
}

/* Four stress components (axial force, torsion, two bending moments) of k samples in the
   nc columns of c listed in cols (those not zero in any of them): comp (k, 4, nc); ca, ct,
   cb (all columns, p): c scaled by 1/A, sqrt(3)/(2 W_b), 1/W_b; best (p): max over samples
   of sigma^2 + tau^2; work: 4 W floats. */
void loop3_stress(long long k, long long p, long long nc, const long long* restrict cols,
                  const float* restrict comp, const float* restrict ca,
                  const float* restrict ct, const float* restrict cb, float* restrict best,
                  float* restrict work) {
  /* the products stay in registers; the von Mises chain runs on the work rows (through
     pointers GCC vectorizes it, on local arrays it unrolls it into scalar code) */
  float *restrict wa = work, *restrict wt = work + W, *restrict wb = work + 2 * W,
        *restrict wc = work + 3 * W;
  for (long long i0 = 0; i0 < p; i0 += W) {
    float* restrict top = best + i0;
    for (int i = 0; i < W; ++i) top[i] = -INFINITY;
    for (long long t = 0; t < k; ++t) {
      const float* restrict row = comp + t * 4 * nc;
      float ax[W], tq[W], ba[W], bb[W];
      for (int i = 0; i < W; ++i) ax[i] = tq[i] = ba[i] = bb[i] = 0.0f;
      for (long long a = 0; a < nc; ++a) {
        const float a0 = row[a], a1 = row[nc + a], a2 = row[2 * nc + a], a3 = row[3 * nc + a];
        const long long col = cols[a] * p + i0;
        const float *restrict caq = ca + col, *restrict ctq = ct + col, *restrict cbq = cb + col;
        for (int i = 0; i < W; ++i) {
          ax[i] = fmaf(a0, caq[i], ax[i]); tq[i] = fmaf(a1, ctq[i], tq[i]);
          ba[i] = fmaf(a2, cbq[i], ba[i]); bb[i] = fmaf(a3, cbq[i], bb[i]);
        }
      }
      for (int i = 0; i < W; ++i) { wa[i] = ax[i]; wt[i] = tq[i]; wb[i] = ba[i]; wc[i] = bb[i]; }
      von_mises_max(wa, wt, wb, wc, top);
    }
  }
}

/* out (m, p) = c_p^T g_j c_p for m matrices g (nc, nc) and p columns c (nc, p), float64,
   summed as numpy's einsum("ip,jik,kp->jp", optimize=True) does when its path is one
   contraction: over i, then k, each term (c_k g_jik) c_i added onto the sum; a zero g_jik
   adds an exact zero and is skipped. */
void loop3_quadratic(long long m, long long nc, long long p, const double* restrict c,
                     const double* restrict g, double* restrict out) {
  for (long long j = 0; j < m; ++j) {
    double* restrict o = out + j * p;
    for (long long e = 0; e < p; ++e) o[e] = 0.0;
    for (long long i = 0; i < nc; ++i) {
      const double* restrict ci = c + i * p;
      for (long long k = 0; k < nc; ++k) {
        const double gik = g[(j * nc + i) * nc + k];
        if (gik == 0.0) continue;
        const double* restrict ck = c + k * p;
        for (long long e = 0; e < p; ++e) o[e] = (ck[e] * gik) * ci[e] + o[e];
      }
    }
  }
}

/* evaluate._torque_numpy's passes after the product, in float64 (the reported evaluations):
   tau (n, rows, p) the output torques (the zero padding rows included, as numpy reads them),
   qdd and w (n, rows; w may be NULL), jr (n, p); out (6, n, p): max and min of tau, max and
   min of tau + qdd jr (product and sum rounded apart), and row by row the sums of
   max(., 0)^2 and of max(., 0) w (numpy's einsums "jtp,jtp->jp", "jtp,jt->jp"). */
void loop3_rows64(long long n, long long rows, long long p, const double* restrict tau,
                  const double* restrict qdd, const double* restrict w,
                  const double* restrict jr, double* restrict out) {
  const long long np_ = n * p;
  for (long long j = 0; j < n; ++j) {
    double *omax = out + j * p, *omin = out + np_ + j * p, *tmax = out + 2 * np_ + j * p,
           *tmin = out + 3 * np_ + j * p, *ss = out + 4 * np_ + j * p,
           *en = out + 5 * np_ + j * p;
    const double* restrict jrj = jr + j * p;
    for (long long e = 0; e < p; ++e) {
      omax[e] = tmax[e] = -INFINITY; omin[e] = tmin[e] = INFINITY; ss[e] = en[e] = 0.0;
    }
    for (long long t = 0; t < rows; ++t) {
      const double* restrict row = tau + (j * rows + t) * p;
      const double q = qdd[j * rows + t], wt = w ? w[j * rows + t] : 0.0;
      for (long long e = 0; e < p; ++e) {
        double v = row[e], prod = q * jrj[e];
        omax[e] = v > omax[e] ? v : omax[e];
        omin[e] = v < omin[e] ? v : omin[e];
        v = v + prod;
        tmax[e] = v > tmax[e] ? v : tmax[e];
        tmin[e] = v < tmin[e] ? v : tmin[e];
        const double pos = v > 0.0 ? v : 0.0;
        const double sq = pos * pos, pw = pos * wt;
        ss[e] = ss[e] + sq;
        en[e] = en[e] + pw;
      }
    }
  }
}
"""
_P = ctypes.c_void_p
_LL = ctypes.c_longlong


@lru_cache(maxsize=1)
def kernel():
    """The library (its `loop3_torque`, `loop3_stress`, `loop3_quadratic` and `loop3_rows64`
    typed) or None
    (no compiler, SYNTH_NO_CODEGEN, build failed: logged once; `symbolic.clibrary`)."""
    from ..symbolic.clibrary import c_library

    lib = c_library("loop3", SOURCE, "loop-3 kernel")
    if lib is None:
        return None
    lib.loop3_torque.restype, lib.loop3_torque.argtypes = None, [_LL] * 2 + [_P] * 11
    lib.loop3_stress.restype, lib.loop3_stress.argtypes = None, [_LL] * 3 + [_P] * 7
    lib.loop3_quadratic.restype, lib.loop3_quadratic.argtypes = None, [_LL] * 3 + [_P] * 3
    lib.loop3_rows64.restype, lib.loop3_rows64.argtypes = None, [_LL] * 3 + [_P] * 5
    return lib


W = 16  # the kernel's register block (designs)


def _padded(a, p_pad):
    """a (rows, P) as float32 C-contiguous with the columns padded by zeros to p_pad (a
    float64 a is rounded to float32 as `astype` does)."""
    out = np.zeros((a.shape[0], p_pad), dtype=np.float32)
    out[:, :a.shape[1]] = a
    return out


def _nonzero_columns(block):
    return np.flatnonzero(np.any(block != 0, axis=0)).astype(np.int64)


class TorqueRows:
    """loop 3's float32 torque rows in the kernel's layout: per joint the moving rows and the
    + copies of the rest rows, only the columns of c that are not zero in them."""

    def __init__(self, m, qdd, w, n_mov, n_rest):
        n = len(n_mov)
        m = m.reshape(n, -1, m.shape[-1])
        qdd, w = qdd.reshape(n, -1), w.reshape(n, -1)
        self.n = n
        self.n_mov = np.asarray(n_mov, dtype=np.int64)
        self.n_rest = np.asarray(n_rest, dtype=np.int64)
        blocks, cols, q, ws = [], [], [], []
        for j in range(n):
            used = slice(0, int(self.n_mov[j] + self.n_rest[j]))
            cj = _nonzero_columns(m[j, used])
            blocks.append(m[j, used][:, cj].ravel())
            cols.append(cj)
            q.append(qdd[j, used])
            ws.append(w[j, used])
        self.n_col = np.array([c.size for c in cols], dtype=np.int64)
        self.cols = np.concatenate(cols)
        self.m = np.ascontiguousarray(np.concatenate(blocks), dtype=np.float32)
        self.qdd = np.ascontiguousarray(np.concatenate(q), dtype=np.float32)
        self.w = np.ascontiguousarray(np.concatenate(ws), dtype=np.float32)
        self.buf_rows = int(self.n_rest.max()) if n else 0
        # the fixed arrays' addresses, taken once (they live as long as this object)
        self.ptrs = tuple(_ptr(a) for a in (self.n_mov, self.n_rest, self.n_col, self.cols,
                                            self.m))
        self.qdd_ptr, self.w_ptr = _ptr(self.qdd), _ptr(self.w)


class StressRows:
    """One tube's four float32 stress components in the kernel's layout: sample by sample,
    only the columns of c that are not zero in any component (a zero term changes no sum)."""

    def __init__(self, comp):
        self.cols = _nonzero_columns(comp.reshape(-1, comp.shape[-1]))
        self.n_samples = comp.shape[1]
        self.comp = np.ascontiguousarray(comp[:, :, self.cols].transpose(1, 0, 2),
                                         dtype=np.float32)
        # the kernel's column list when the scaled c holds only the rows in `cols`
        self.local = np.arange(self.cols.size, dtype=np.int64)
        self.local_ptr, self.comp_ptr = _ptr(self.local), _ptr(self.comp)


def _ptr(a):
    return None if a is None else a.ctypes.data


def torque_pass(lib, rows: TorqueRows, c, jr, energy: bool = True):
    """(max tau, min tau, max tau2, min tau2, sum pos^2, sum pos w), each n x P float32, of
    loop 3's torque rows times c (nc x P) (see the module docstring); c and jr (n x P) are
    rounded to float32 (`_padded`) when they are float64."""
    p = c.shape[1]
    p_pad = -(-p // W) * W
    out = np.empty((6, rows.n, p_pad), dtype=np.float32)
    buf = np.empty(max(1, rows.buf_rows) * W, dtype=np.float32)
    c, jr = _padded(c, p_pad), _padded(jr, p_pad)
    lib.loop3_torque(rows.n, p_pad, *rows.ptrs, c.ctypes.data, rows.qdd_ptr,
                     rows.w_ptr if energy else None, jr.ctypes.data, out.ctypes.data,
                     buf.ctypes.data)
    return out[:, :, :p]


def stress_pass(lib, rows: StressRows, ca, ct, cb):
    """max over samples of (|N|/A + M_b/W_b)^2 + (|T|/W_t)^2 per design (P, float32)."""
    p = ca.shape[1]
    p_pad = -(-p // W) * W
    best = np.empty(p_pad, dtype=np.float32)
    work = np.empty(4 * W, dtype=np.float32)
    ca, ct, cb = (_padded(x, p_pad) for x in (ca, ct, cb))
    lib.loop3_stress(rows.n_samples, p_pad, rows.cols.size, _ptr(rows.cols), _ptr(rows.comp),
                     _ptr(ca), _ptr(ct), _ptr(cb), _ptr(best), _ptr(work))
    return best[:p]


def stress_peaks(lib, rows: StressRows, c, area, w_bend):
    """`stress_pass` of c (nc x P, float64) scaled by the section (area, w_bend: P) as
    `evaluate._von_mises_peak` scales it, only the rows of c the tube's components use
    scaled and rounded to float32 (the others never enter a sum)."""
    p = c.shape[1]
    p_pad = -(-p // W) * W
    used = c[rows.cols]
    scaled = np.zeros((3, used.shape[0], p_pad), dtype=np.float32)
    scaled[0, :, :p] = used / area
    scaled[1, :, :p] = used * (np.sqrt(3.0) / (2 * w_bend))
    scaled[2, :, :p] = used / w_bend
    best = np.empty(p_pad, dtype=np.float32)
    work = np.empty(4 * W, dtype=np.float32)
    ptr = scaled.ctypes.data
    step = scaled.strides[0]
    lib.loop3_stress(rows.n_samples, p_pad, rows.cols.size, rows.local_ptr, rows.comp_ptr,
                     ptr, ptr + step, ptr + 2 * step, best.ctypes.data, work.ctypes.data)
    return best[:p]


def quadratic_forms(lib, c, grams):
    """c_p^T g c_p (m x P, float64) for grams (m, nc, nc) and c (nc, P): numpy's einsum
    ("ip,jik,kp->jp", optimize=True) to the bit where its path is one contraction."""
    c = np.ascontiguousarray(c, dtype=np.float64)
    grams = np.ascontiguousarray(grams, dtype=np.float64)
    out = np.empty((grams.shape[0], c.shape[1]))
    lib.loop3_quadratic(grams.shape[0], c.shape[0], c.shape[1], c.ctypes.data,
                        grams.ctypes.data, out.ctypes.data)
    return out


def rows64(lib, tau, qdd, w, jr):
    """`loop3_rows64` of tau (n, rows, p), qdd and w (n, rows, w may be None), jr (n, p), all
    float64: (max tau, min tau, max tau2, min tau2, sum pos^2, sum pos w), each n x p."""
    n, rows, p = tau.shape
    tau, qdd, jr = (np.ascontiguousarray(a, dtype=np.float64) for a in (tau, qdd, jr))
    w = None if w is None else np.ascontiguousarray(w, dtype=np.float64)
    out = np.empty((6, n, p))
    lib.loop3_rows64(n, rows, p, tau.ctypes.data, qdd.ctypes.data, _ptr(w), jr.ctypes.data,
                     out.ctypes.data)
    return out
