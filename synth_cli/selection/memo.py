"""Loop 3's GA evaluations in one compiled call per block, with the passes remembered.

A lane of `kernel.py`'s `loop3_torque` / `loop3_stress` (one design) depends on its own inputs
only: for a joint the used columns of c and its reflected inertia jr, for a tube the used
columns of c scaled by its section (all rounded to float32 as the passes read them). The GA's
designs share most of their genes, so most of these inputs repeat an earlier evaluation (in the
SCARA example about 55 % of the passes' work). Each joint and tube has a hash table (`memo_t`,
open addressing on the inputs' bits) of the inputs seen and their results; a block's new inputs
are gathered W at a time and computed by the unchanged passes, every design's results are then
read from the table. `loop3_ga_block` does that for the joints and the tubes and writes the
drive and stress constraint rows of `evaluate._block` from the results (its numpy expressions
operation by operation, float64), so a block is one call instead of about a hundred numpy
calls. Same inputs, same operations: the same bits as the compiled path without memo
(tests/test_selection_memo.py). One `GABlock` per evaluator (`PopulationEvaluator` with
memo=True, the GA's); a table is emptied when it would exceed MEMO_ENTRIES designs; nothing is
locked (the evaluator keeps it to threads = 1).
"""

from __future__ import annotations

import ctypes
from functools import lru_cache

import numpy as np

from .kernel import SOURCE as PASSES, TorqueRows, W, _ptr

SOURCE = PASSES + r"""
#include <stdint.h>
#include <string.h>
typedef struct {
  long long kw, nv, cap, count, nslots;  /* key and value floats per entry; slots: 2^k */
  float *keys, *vals;
  long long *slots;                      /* entry index or -1 */
} memo_t;

static long long memo_slot(const memo_t *mm, const float *key) {
  uint64_t h = 0x9E3779B97F4A7C15ULL;
  for (long long a = 0; a < mm->kw; ++a) {
    uint32_t b;
    memcpy(&b, key + a, 4);
    h = (h ^ b) * 0xBF58476D1CE4E5B9ULL;
  }
  h ^= h >> 29;
  long long s = (long long)(h & (uint64_t)(mm->nslots - 1));
  while (mm->slots[s] >= 0 &&
         memcmp(mm->keys + mm->slots[s] * mm->kw, key, mm->kw * sizeof(float)) != 0)
    s = (s + 1) & (mm->nslots - 1);
  return s;
}

/* the entry of key (found: *fresh = 0; else added, its values to be written: *fresh = 1);
   the caller keeps count + new keys <= cap and nslots >= 2 cap */
static long long memo_find(memo_t *mm, const float *key, int *fresh) {
  const long long s = memo_slot(mm, key);
  if (mm->slots[s] >= 0) { *fresh = 0; return mm->slots[s]; }
  const long long e = mm->count++;
  memcpy(mm->keys + e * mm->kw, key, mm->kw * sizeof(float));
  mm->slots[s] = e;
  *fresh = 1;
  return e;
}

/* the slots of the count entries again (after the arrays grew) */
void loop3_memo_rehash(memo_t *mm) {
  for (long long s = 0; s < mm->nslots; ++s) mm->slots[s] = -1;
  for (long long e = 0; e < mm->count; ++e) mm->slots[memo_slot(mm, mm->keys + e * mm->kw)] = e;
}

/* loop3_torque with one memo per joint (memos[j]: kw = ncol[j] + 1, the used columns of c
   and jr; nv = 6): only designs whose key is new get computed, W of them at a time through
   loop3_torque on their gathered columns; c (nc_all, p), jr (n, p), out (6, n, p);
   work: (max ncol + 1) + 7 W + 3 p floats-or-indices (see below), buf as loop3_torque */
void loop3_torque_memo(long long n, long long p, const long long* restrict nmov,
                       const long long* restrict nrest, const long long* restrict ncol,
                       const long long* restrict cols, const float* restrict m,
                       const float* restrict c, const float* restrict qdd,
                       const float* restrict w, const float* restrict jr, float* restrict out,
                       float* restrict buf, memo_t* memos, long long* restrict idx,
                       long long* restrict miss, long long* restrict ment,
                       long long* restrict ident, float* restrict fwork) {
  const float* mj = m;
  const float* qj = qdd;
  const float* wj = w;
  const long long* cj = cols;
  for (long long j = 0; j < n; ++j) {
    memo_t* mm = memos + j;
    long long k = nmov[j], r = nrest[j], nc = ncol[j], nm = 0;
    float* key = fwork;                      /* nc + 1 */
    float* cl = fwork + nc + 1;              /* nc x W gathered columns */
    float* jrl = cl + nc * W;                /* W */
    float* o6 = jrl + W;                     /* 6 x W */
    for (long long a = 0; a < nc; ++a) ident[a] = a;
    for (long long e = 0; e < p; ++e) {
      for (long long a = 0; a < nc; ++a) key[a] = c[cj[a] * p + e];
      key[nc] = jr[j * p + e];
      int fresh;
      idx[e] = memo_find(mm, key, &fresh);
      if (fresh) { miss[nm] = e; ment[nm] = idx[e]; ++nm; }
    }
    for (long long b0 = 0; b0 < nm; b0 += W) {
      const long long lanes = nm - b0 < W ? nm - b0 : W;
      for (long long a = 0; a < nc; ++a)
        for (long long i = 0; i < W; ++i)
          cl[a * W + i] = i < lanes ? c[cj[a] * p + miss[b0 + i]] : 0.0f;
      for (long long i = 0; i < W; ++i) jrl[i] = i < lanes ? jr[j * p + miss[b0 + i]] : 0.0f;
      loop3_torque(1, W, &k, &r, &nc, ident, mj, cl, qj, wj, jrl, o6, buf);
      for (long long i = 0; i < lanes; ++i)
        for (int s = 0; s < 6; ++s) mm->vals[ment[b0 + i] * 6 + s] = o6[s * W + i];
    }
    for (int s = 0; s < 6; ++s)
      for (long long e = 0; e < p; ++e) out[(s * n + j) * p + e] = mm->vals[idx[e] * 6 + s];
    mj += (k + r) * nc;
    qj += k + r;
    if (wj) wj += k + r;
    cj += nc;
  }
}

/* stress_peaks with a memo (kw = 3 nc: the scaled columns, nv = 1): c (rows, p) float64,
   area, w_bend (p); the used columns cols of c scaled as evaluate._von_mises_peak scales
   them and rounded to float32 are the key; comp (k, 4, nc) as loop3_stress with the local
   columns ident; best (p); work: 3 nc (W + 1) + 2 W floats, 3 p indices */
void loop3_stress_memo(long long k, long long p, long long nc, const long long* restrict cols,
                       const long long* restrict ident, const float* restrict comp,
                       const double* restrict c, const double* restrict area,
                       const double* restrict w_bend, float* restrict best, memo_t* mm,
                       long long* restrict idx, long long* restrict miss,
                       long long* restrict ment, float* restrict fwork) {
  float* key = fwork;                        /* 3 nc */
  float* sc = fwork + 3 * nc;                /* 3 x nc x W: ca, ct, cb */
  float* bl = sc + 3 * nc * W;               /* W */
  float* work = bl + W;                      /* 4 W */
  long long nm = 0;
  const double sqrt3 = sqrt(3.0);
  for (long long e = 0; e < p; ++e) {
    const double a_e = area[e], wb = w_bend[e], st = sqrt3 / (2 * wb);
    for (long long a = 0; a < nc; ++a) {
      const double v = c[cols[a] * p + e];
      key[a] = (float)(v / a_e);
      key[nc + a] = (float)(v * st);
      key[2 * nc + a] = (float)(v / wb);
    }
    int fresh;
    idx[e] = memo_find(mm, key, &fresh);
    if (fresh) { miss[nm] = e; ment[nm] = idx[e]; ++nm; }
  }
  for (long long b0 = 0; b0 < nm; b0 += W) {
    const long long lanes = nm - b0 < W ? nm - b0 : W;
    for (int q = 0; q < 3; ++q)
      for (long long a = 0; a < nc; ++a)
        for (long long i = 0; i < W; ++i)
          sc[(q * nc + a) * W + i] =
              i < lanes ? mm->keys[ment[b0 + i] * 3 * nc + q * nc + a] : 0.0f;
    loop3_stress(k, W, nc, ident, comp, sc, sc + nc * W, sc + 2 * nc * W, bl, work);
    for (long long i = 0; i < lanes; ++i) mm->vals[ment[b0 + i]] = bl[i];
  }
  for (long long e = 0; e < p; ++e) best[e] = mm->vals[idx[e]];
}

/* numpy's maximum: a NaN wins, else the larger, the second when equal */
static inline float max_f(float a, float b) { return isnan(a) ? a : isnan(b) ? b : a > b ? a : b; }
static inline double max_d(double a, double b) { return isnan(a) ? a : isnan(b) ? b : a > b ? a : b; }

typedef struct {  /* one tube's stress rows (kernel.StressRows) */
  long long k, nc;
  const long long *cols, *ident;
  const float *comp;
} tube_t;

/* One GA block in one call: loop3_torque_memo, the drive constraints of evaluate._block from
   its results (the numpy expressions operation by operation, float64), each tube's
   loop3_stress_memo and its row sqrt(peak) / limit - 1. tp (6, n, p) the torque results;
   forms (3 n, p): c^T G c for gram_out, gram[0], gram[1]; hc (2, n, p): h[a] c; q2 (2, n);
   jr (n, p) float64 and jr32 its float32 copy, c64 (rows, p) and c32; mt (7, n, p), tt (9,
   n, p): space.drive_tables; g (p, width): columns 6 j .. 6 j + 5 per joint, then the tubes. */
void loop3_ga_block(long long n, long long p, double n_t, const long long* nmov,
                    const long long* nrest, const long long* ncol, const long long* cols,
                    const float* m, const float* qdd, const float* w, const float* c32,
                    const float* jr32, float* tp, float* buf, memo_t* tmemos,
                    long long* ints, float* fwork, const double* forms, const double* hc,
                    const double* q2, const double* jr, const double* mt, const double* tt,
                    const double* qd_max, double* g, long long width, long long nt,
                    const tube_t* tubes, memo_t* smemos, const double* c64,
                    const double* area, const double* w_bend, double limit, float* sbest) {
  const long long np_ = n * p;
  loop3_torque_memo(n, p, nmov, nrest, ncol, cols, m, c32, qdd, w, jr32, tp, buf, tmemos,
                    ints, ints + p, ints + 2 * p, ints + 3 * p, fwork);
  for (long long j = 0; j < n; ++j)
    for (long long e = 0; e < p; ++e) {
      const long long i = j * p + e;
      const float out_peak = max_f(tp[i], -tp[np_ + i]);
      const float mx = max_f(tp[2 * np_ + i], 0.0f), mn = max_f(-tp[3 * np_ + i], 0.0f);
      const double ss_pos = (double)tp[4 * np_ + i];
      const double jv = jr[i], two_jr = 2 * jv, jr2 = jv * jv;
      const double ss_rest = (forms[2 * np_ + i] + two_jr * hc[np_ + i]) + jr2 * q2[n + j];
      const double ss_mov = (forms[np_ + i] + two_jr * hc[i]) + jr2 * q2[j];
      const double ss_neg = max_d(ss_mov - (ss_pos - ss_rest), 0.0);
      const double r = tt[i], eta = tt[np_ + i];
      const double f_mot = 1 / (r * eta), f_gen = eta / r;
      const double peak = max_d(f_mot * (double)mx, f_gen * (double)mn);
      const double rms = sqrt((f_mot * f_mot * ss_pos + f_gen * f_gen * ss_neg) / n_t);
      const double speed = r * qd_max[j];
      double* gr = g + e * width + 6 * j;
      gr[0] = peak / mt[4 * np_ + i] - 1;
      gr[1] = rms / mt[5 * np_ + i] - 1;
      gr[2] = speed / mt[6 * np_ + i] - 1;
      gr[3] = speed / tt[6 * np_ + i] - 1;
      gr[4] = (double)out_peak / tt[7 * np_ + i] - 1;
      gr[5] = sqrt(forms[i] / n_t) / tt[8 * np_ + i] - 1;
    }
  for (long long t = 0; t < nt; ++t) {
    const tube_t* tb = tubes + t;
    loop3_stress_memo(tb->k, p, tb->nc, tb->cols, tb->ident, tb->comp, c64, area + t * p,
                      w_bend + t * p, sbest, smemos + t, ints, ints + p, ints + 2 * p, fwork);
    for (long long e = 0; e < p; ++e)
      g[e * width + 6 * n + t] = sqrt((double)sbest[e]) / limit - 1;
  }
}
"""
_P = ctypes.c_void_p
_LL = ctypes.c_longlong


@lru_cache(maxsize=1)
def memo_kernel():
    """The passes' library with the remembered entries (`loop3_torque_memo`,
    `loop3_stress_memo`, `loop3_memo_rehash` typed) or None (no compiler, SYNTH_NO_CODEGEN,
    build failed: logged once; `symbolic.clibrary`)."""
    from ..symbolic.clibrary import c_library

    lib = c_library("loop3memo", SOURCE, "loop-3 remembered passes")
    if lib is None:
        return None
    lib.loop3_memo_rehash.restype, lib.loop3_memo_rehash.argtypes = None, [_P]
    lib.loop3_torque_memo.restype = None
    lib.loop3_torque_memo.argtypes = [_LL] * 2 + [_P] * 17
    lib.loop3_stress_memo.restype = None
    lib.loop3_stress_memo.argtypes = [_LL] * 3 + [_P] * 12
    lib.loop3_ga_block.restype = None
    lib.loop3_ga_block.argtypes = ([_LL, _LL, ctypes.c_double] + [_P] * 22 + [_LL, _LL]
                                   + [_P] * 5 + [ctypes.c_double, _P])
    return lib


class _MemoStruct(ctypes.Structure):
    _fields_ = [("kw", _LL), ("nv", _LL), ("cap", _LL), ("count", _LL), ("nslots", _LL),
                ("keys", _P), ("vals", _P), ("slots", _P)]


MEMO_ENTRIES = 1 << 14  # designs remembered per joint or tube (then it starts again)


class Memo:
    """The remembered results of one joint's (or tube's) pass by their exact float32 inputs:
    the arrays the C table (`memo_t`, `struct`: this object's or an element of a ctypes
    array) points into, grown as designs arrive, emptied when MEMO_ENTRIES would be exceeded
    (a GA of the default settings evaluates about 10 000 designs)."""

    def __init__(self, kw: int, nv: int, cap: int = 256, struct=None):
        self.struct = _MemoStruct() if struct is None else struct
        self.struct.kw, self.struct.nv = kw, nv
        self._alloc(cap, keep=False)

    def _alloc(self, cap, keep):
        st = self.struct
        keys = np.empty((cap, st.kw), dtype=np.float32)
        vals = np.empty((cap, st.nv), dtype=np.float32)
        if keep:
            keys[:st.count], vals[:st.count] = self.keys[:st.count], self.vals[:st.count]
        else:
            st.count = 0
        self.keys, self.vals = keys, vals
        self.slots = np.full(2 * cap, -1, dtype=np.int64)
        st.cap, st.nslots = cap, 2 * cap
        st.keys, st.vals, st.slots = keys.ctypes.data, vals.ctypes.data, self.slots.ctypes.data

    def reserve(self, lib, p: int) -> None:
        """Room for p more entries (grown to a power of two, or emptied)."""
        st = self.struct
        if st.count + p > max(MEMO_ENTRIES, p):
            self._alloc(max(st.cap, 1 << int(p - 1).bit_length()), keep=False)
            return
        if st.count + p <= st.cap:
            return
        cap = st.cap
        while cap < st.count + p:
            cap *= 2
        self._alloc(cap, keep=True)
        lib.loop3_memo_rehash(ctypes.byref(st))


class MemoArray:
    """`Memo`s whose tables sit side by side in one ctypes array (`address`): one per joint
    (keys: its used columns of c and jr, 6 values) or per tube (keys: the 3 nc scaled
    columns, 1 value)."""

    def __init__(self, widths, nv):
        self.array = (_MemoStruct * max(1, len(widths)))()
        self.memos = [Memo(int(kw), nv, struct=self.array[j]) for j, kw in enumerate(widths)]
        self.address = ctypes.addressof(self.array)

    def reserve(self, lib, p):
        for mm in self.memos:
            st = mm.struct
            if st.count + p > st.cap or st.count + p > MEMO_ENTRIES:
                mm.reserve(lib, p)


class TorqueMemo(MemoArray):
    """One `Memo` per joint of a `TorqueRows`."""

    def __init__(self, rows: "TorqueRows"):
        super().__init__([int(nc) + 1 for nc in rows.n_col], 6)
        self.max_col = int(rows.n_col.max()) if len(self.memos) else 0


class _TubeStruct(ctypes.Structure):
    _fields_ = [("k", _LL), ("nc", _LL), ("cols", _P), ("ident", _P), ("comp", _P)]


class GABlock:
    """Everything `loop3_ga_block` reads besides a block's own arrays, built once per
    evaluator: the torque rows and memos, the tubes' rows and memos, and work arrays per block
    size (their addresses taken once; `.ctypes.data` costs microseconds)."""

    def __init__(self, lib, rows: TorqueRows, stress: list, q2, qd_max, grams):
        self.lib, self.rows = lib, rows
        self.torque = TorqueMemo(rows)
        self.stress = MemoArray([3 * r.cols.size for r in stress], 1)
        self.tubes = (_TubeStruct * max(1, len(stress)))()
        for t, r in enumerate(stress):
            self.tubes[t] = _TubeStruct(r.n_samples, r.cols.size, r.cols.ctypes.data,
                                        r.local_ptr, r.comp_ptr)
        self.n_tubes = len(stress)
        self._keep = (q2, qd_max, grams, stress)
        self.q2 = np.ascontiguousarray(q2, dtype=np.float64)
        self.qd_max = np.ascontiguousarray(qd_max, dtype=np.float64)
        self.grams = np.ascontiguousarray(grams, dtype=np.float64)
        self.fixed = tuple(_ptr(a) for a in (self.q2, self.qd_max, self.grams))
        max_nc = max([self.torque.max_col] + [r.cols.size for r in stress])
        self.n_fwork = max(max_nc + 1 + max_nc * W + 7 * W, 3 * max_nc * (W + 1) + 5 * W)
        self.buf = np.empty(max(1, rows.buf_rows) * W, dtype=np.float32)
        self.buf_ptr = self.buf.ctypes.data
        self._work = {}

    def work(self, p, n_c):
        """(arrays, addresses) of the work arrays for blocks of p designs."""
        w = self._work.get(p)
        if w is None:
            n = self.rows.n
            arrays = dict(tp=np.empty((6, n, p), dtype=np.float32),
                          ints=np.empty(4 * p + self.n_fwork, dtype=np.int64),
                          fwork=np.empty(self.n_fwork, dtype=np.float32),
                          c32=np.empty((n_c, p), dtype=np.float32),
                          jr32=np.empty((n, p), dtype=np.float32),
                          forms=np.empty((self.grams.shape[0], p)),
                          hc=np.empty((2, n, p)),
                          sbest=np.empty(p, dtype=np.float32))
            w = self._work[p] = (arrays, {k: a.ctypes.data for k, a in arrays.items()})
        return w
