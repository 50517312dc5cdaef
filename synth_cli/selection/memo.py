"""Loop 3's compiled passes remembered: each joint's torque pass and each tube's stress pass
(`kernel.py`) computed only for designs whose exact float32 inputs are new.

A lane of `loop3_torque` / `loop3_stress` (one design) depends on its own inputs only: for a
joint the used columns of c and its reflected inertia jr, for a tube the used columns of c
scaled by its section (all rounded to float32 as the passes read them). The GA's designs share
most of their genes, so most of these inputs repeat an earlier evaluation (in the SCARA
example about 55 % of the passes' work). Here each joint and tube has a hash table (`memo_t`,
open addressing on the inputs' bits) of the inputs seen and their results; a block's new
inputs are gathered W at a time and computed by the unchanged passes, every design's results
are then read from the table. Same inputs, same operations: the same bits as `torque_pass` and
`stress_peaks` (tests/test_selection_memo.py). One table per evaluator (`PopulationEvaluator`
with memo=True, the GA's), emptied when it would exceed MEMO_ENTRIES designs; not locked (the
evaluator keeps it to threads = 1).
"""

from __future__ import annotations

import ctypes
from functools import lru_cache

import numpy as np

from .kernel import SOURCE as PASSES, StressRows, TorqueRows, W, _ptr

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
    return lib


class _MemoStruct(ctypes.Structure):
    _fields_ = [("kw", _LL), ("nv", _LL), ("cap", _LL), ("count", _LL), ("nslots", _LL),
                ("keys", _P), ("vals", _P), ("slots", _P)]


MEMO_ENTRIES = 1 << 14  # designs remembered per joint or tube (then it starts again)


class Memo:
    """The remembered results of one joint's (or tube's) pass by their exact float32 inputs:
    the arrays the C table (`memo_t`) points into, grown as designs arrive, emptied when
    MEMO_ENTRIES would be exceeded (a GA of the default settings evaluates about 10 000)."""

    def __init__(self, kw: int, nv: int, cap: int = 256):
        self.struct = _MemoStruct(kw, nv, 0, 0, 0, None, None, None)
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


class TorqueMemo:
    """One `Memo` per joint of a `TorqueRows` (keys: the joint's used columns of c and jr)."""

    def __init__(self, rows: "TorqueRows"):
        self.memos = [Memo(int(nc) + 1, 6) for nc in rows.n_col]
        self.array = (_MemoStruct * len(self.memos))()
        self.max_col = int(rows.n_col.max()) if len(self.memos) else 0

    def sync(self, lib, p):
        for j, mm in enumerate(self.memos):
            mm.reserve(lib, p)
            self.array[j] = mm.struct

    def store(self):
        for j, mm in enumerate(self.memos):
            mm.struct.count = self.array[j].count


def torque_pass_memo(lib, rows: TorqueRows, memo: TorqueMemo, c, jr, energy: bool = True):
    """`torque_pass` computing only the designs whose inputs (per joint: its used columns of
    c and jr, as float32) the memo has not seen; the same values."""
    p = c.shape[1]
    out = np.empty((6, rows.n, p), dtype=np.float32)
    buf = np.empty(max(1, rows.buf_rows) * W, dtype=np.float32)
    c = np.ascontiguousarray(c, dtype=np.float32)
    jr = np.ascontiguousarray(jr, dtype=np.float32)
    ints = np.empty(3 * p + max(1, memo.max_col), dtype=np.int64)
    fwork = np.empty(memo.max_col + 1 + memo.max_col * W + 7 * W, dtype=np.float32)
    memo.sync(lib, p)
    base = ints.ctypes.data
    lib.loop3_torque_memo(rows.n, p, *rows.ptrs, c.ctypes.data, rows.qdd_ptr,
                          rows.w_ptr if energy else None, jr.ctypes.data, out.ctypes.data,
                          buf.ctypes.data, ctypes.addressof(memo.array), base, base + 8 * p,
                          base + 16 * p, base + 24 * p, fwork.ctypes.data)
    memo.store()
    return out


def stress_peaks_memo(lib, rows: StressRows, memo: Memo, c, area, w_bend):
    """`stress_peaks` computing only the designs whose scaled columns (the memo's keys)
    are new; the same values."""
    p = c.shape[1]
    nc = rows.cols.size
    c = np.ascontiguousarray(c, dtype=np.float64)
    area = np.ascontiguousarray(area, dtype=np.float64)
    w_bend = np.ascontiguousarray(w_bend, dtype=np.float64)
    best = np.empty(p, dtype=np.float32)
    ints = np.empty(3 * p, dtype=np.int64)
    fwork = np.empty(3 * nc * (W + 1) + 5 * W, dtype=np.float32)
    memo.reserve(lib, p)
    base = ints.ctypes.data
    lib.loop3_stress_memo(rows.n_samples, p, nc, _ptr(rows.cols), rows.local_ptr,
                          rows.comp_ptr, c.ctypes.data, area.ctypes.data, w_bend.ctypes.data,
                          best.ctypes.data, ctypes.byref(memo.struct), base, base + 8 * p,
                          base + 16 * p, fwork.ctypes.data)
    return best
