"""The GA's random draws and offspring as compiled loops (`ga.py`'s hot path outside the
evaluations), drawing from the numpy generator's own bit generator.

numpy's `Generator` calls for a generation (`random`, `integers` with per-gene bounds,
`permutation`) are a few microseconds of work each behind tens of microseconds of argument
checks and broadcasting; a generation makes about twenty of them. Here the same draws are made
in C through the generator's `bitgen_t` interface (`Generator.bit_generator.ctypes`), one
number after another in numpy's order and with numpy's algorithms:

- `random()`: `next_double`;
- `integers(0, upper)` (int64, upper - 1 < 2^32 - 1): numpy's unmasked Lemire rejection on
  `next_uint32` (`random_bounded_uint64`), no draw where upper == 1;
- `permutation(n)`: the Fisher-Yates shuffle of `arange(n)` from the last element down, each
  index by masked rejection (`random_interval` on `next_uint32`).

So the generator ends in the same state and the GA takes the same path as with the numpy
calls (`ga._offspring_numpy` and `ga._mutate` stay as the reference and for machines without a
C compiler; tests/test_selection_gadraws.py compares both on random states). Built once per
machine into the compiled-code cache (`symbolic.clibrary`); None without a compiler.
"""

from __future__ import annotations

import ctypes
from functools import lru_cache

import numpy as np

SOURCE = r"""
#include <stdint.h>
#include <string.h>
typedef struct {
  void *state;
  uint64_t (*next_uint64)(void *st);
  uint32_t (*next_uint32)(void *st);
  double (*next_double)(void *st);
  uint64_t (*next_raw)(void *st);
} bitgen_t;

/* integers(0, upper) for 1 <= upper <= 2^32 - 1: numpy's random_bounded_uint64 (rng =
   upper - 1, off 0, Lemire's method without a mask) */
static inline int64_t below(bitgen_t *g, int64_t upper) {
  const uint32_t rng = (uint32_t)(upper - 1);
  if (rng == 0) return 0;
  const uint32_t rng_excl = rng + 1;
  uint64_t m = (uint64_t)g->next_uint32(g->state) * rng_excl;
  uint32_t leftover = (uint32_t)(m & 0xFFFFFFFFUL);
  if (leftover < rng_excl) {
    const uint32_t threshold = (UINT32_MAX - rng) % rng_excl;
    while (leftover < threshold) {
      m = (uint64_t)g->next_uint32(g->state) * rng_excl;
      leftover = (uint32_t)(m & 0xFFFFFFFFUL);
    }
  }
  return (int64_t)(m >> 32);
}

/* random_interval(max) for max < 2^32: the smallest mask >= max, rejection */
static inline int64_t interval(bitgen_t *g, uint64_t max) {
  if (max == 0) return 0;
  uint64_t mask = max, value;
  mask |= mask >> 1; mask |= mask >> 2; mask |= mask >> 4; mask |= mask >> 8;
  mask |= mask >> 16; mask |= mask >> 32;
  while ((value = (g->next_uint32(g->state) & mask)) > max) {}
  return (int64_t)value;
}

/* ga._mutate in place on the p x n rows x: hit, step (random each), reset (integers(0,
   upper) per gene), walk (integers(0, 2): -1 or +1), in this order; work: 2 p n doubles,
   2 p n int64 */
void ga_mutate(bitgen_t *g, long long p, long long n, int64_t *x, const int64_t *upper,
               double rate, double *dwork, int64_t *iwork) {
  const long long N = p * n;
  double *hit = dwork, *step = dwork + N;
  int64_t *reset = iwork, *walk = iwork + N;
  for (long long i = 0; i < N; ++i) hit[i] = g->next_double(g->state);
  for (long long i = 0; i < N; ++i) step[i] = g->next_double(g->state);
  for (long long i = 0; i < N; ++i) reset[i] = below(g, upper[i % n]);
  for (long long i = 0; i < N; ++i) walk[i] = below(g, 2) ? 1 : -1;
  for (long long i = 0; i < N; ++i) {
    if (!(hit[i] < rate)) continue;
    if (step[i] < 0.5) {
      int64_t v = x[i] + walk[i], top = upper[i % n] - 1;
      v = v > 0 ? v : 0;
      x[i] = v < top ? v : top;
    } else {
      x[i] = reset[i];
    }
  }
}

/* one generation's kids (p x n) of the ranked population x (p x n): binary tournaments
   (integers(0, p) twice p), mates by permutation(p), crossover (random(p) < cross_rate and
   random(p, n) < 0.5), then ga_mutate; work: as ga_mutate plus 2 p int64 more */
void ga_offspring(bitgen_t *g, long long p, long long n, const int64_t *x,
                  const int64_t *upper, double rate, double cross_rate, int64_t *kids,
                  double *dwork, int64_t *iwork) {
  int64_t *win = iwork, *perm = iwork + 2 * p;
  for (long long i = 0; i < 2 * p; ++i) win[i] = below(g, p);
  for (long long i = 0; i < p; ++i) perm[i] = i;
  for (long long i = p - 1; i >= 1; --i) {
    int64_t j = interval(g, (uint64_t)i), t = perm[i];
    perm[i] = perm[j]; perm[j] = t;
  }
  double *row = dwork, *gene = dwork + p;
  for (long long i = 0; i < p; ++i) row[i] = g->next_double(g->state);
  for (long long i = 0; i < p * n; ++i) gene[i] = g->next_double(g->state);
  for (long long i = 0; i < p; ++i) {
    /* parents[i] = x[min(a_i, b_i)], mates[i] = parents[perm[i]] */
    const int64_t a = win[i] < win[p + i] ? win[i] : win[p + i];
    const long long k = perm[i];
    const int64_t b = win[k] < win[p + k] ? win[k] : win[p + k];
    const int cross = row[i] < cross_rate;
    for (long long j = 0; j < n; ++j)
      kids[i * n + j] = (cross && gene[i * n + j] < 0.5) ? x[b * n + j] : x[a * n + j];
  }
  ga_mutate(g, p, n, kids, upper, rate, dwork, iwork);
}

/* the re-mutation of the k duplicate kids rows (in order): ga_mutate on their rows, then
   one forced gene each (integers(0, n), k of them) reset to integers(0, upper[gene]);
   work: as ga_mutate for k rows plus k n int64 for the gathered rows */
void ga_remutate(bitgen_t *g, long long k, long long n, const int64_t *rows, int64_t *kids,
                 const int64_t *upper, double rate, double *dwork, int64_t *iwork) {
  int64_t *sub = iwork + 2 * k * n, *forced = iwork;
  for (long long i = 0; i < k; ++i) memcpy(sub + i * n, kids + rows[i] * n, n * sizeof(int64_t));
  ga_mutate(g, k, n, sub, upper, rate, dwork, iwork);
  for (long long i = 0; i < k; ++i) forced[i] = below(g, n);
  for (long long i = 0; i < k; ++i) sub[i * n + forced[i]] = below(g, upper[forced[i]]);
  for (long long i = 0; i < k; ++i) memcpy(kids + rows[i] * n, sub + i * n, n * sizeof(int64_t));
}

/* dup[k] = kid k (of nk rows, n genes) equals a row of the population x (np rows) or an
   earlier kid: the set logic of ga.run_ga, with an open-addressing table of row indices
   (slots: a power of two >= 2 (np + nk), -1 empty; rows >= np are kids) */
void ga_duplicates(long long np_, long long nk, long long n, const int64_t *x,
                   const int64_t *kids, long long slots, int64_t *table, unsigned char *dup) {
  for (long long s = 0; s < slots; ++s) table[s] = -1;
  for (long long r = 0; r < np_ + nk; ++r) {
    const int64_t *row = r < np_ ? x + r * n : kids + (r - np_) * n;
    uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (long long j = 0; j < n; ++j) h = (h ^ (uint64_t)row[j]) * 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 31;
    long long s = (long long)(h & (uint64_t)(slots - 1));
    int found = 0;
    while (table[s] >= 0) {
      const int64_t t = table[s];
      const int64_t *other = t < np_ ? x + t * n : kids + (t - np_) * n;
      if (memcmp(other, row, n * sizeof(int64_t)) == 0) { found = 1; break; }
      s = (s + 1) & (slots - 1);
    }
    if (!found) table[s] = r;
    if (r >= np_) dup[r - np_] = (unsigned char)found;
  }
}

/* run_ga's duplicate loop: up to `rounds` times, the kids that duplicate (ga_duplicates)
   re-mutated (ga_remutate), until none does; work: table (slots), dup (nk), rows (nk),
   and ga_remutate's for nk rows */
void ga_dedupe(bitgen_t *g, long long np_, long long nk, long long n, const int64_t *x,
               int64_t *kids, const int64_t *upper, double rate, long long rounds,
               long long slots, int64_t *table, unsigned char *dup, int64_t *rows,
               double *dwork, int64_t *iwork) {
  for (long long round = 0; round < rounds; ++round) {
    ga_duplicates(np_, nk, n, x, kids, slots, table, dup);
    long long k = 0;
    for (long long i = 0; i < nk; ++i) if (dup[i]) rows[k++] = i;
    if (k == 0) break;
    ga_remutate(g, k, n, rows, kids, upper, rate, dwork, iwork);
  }
}
"""

_P = ctypes.c_void_p
_LL = ctypes.c_longlong
_D = ctypes.c_double


@lru_cache(maxsize=1)
def library():
    """The library (its `ga_mutate`, `ga_offspring`, `ga_remutate` typed) or None (no
    compiler, SYNTH_NO_CODEGEN, build failed: logged once; `symbolic.clibrary`)."""
    from ..symbolic.clibrary import c_library

    lib = c_library("gadraws", SOURCE, "GA draws kernel")
    if lib is None:
        return None
    lib.ga_mutate.restype, lib.ga_mutate.argtypes = None, [_P, _LL, _LL, _P, _P, _D, _P, _P]
    lib.ga_offspring.restype = None
    lib.ga_offspring.argtypes = [_P, _LL, _LL, _P, _P, _D, _D, _P, _P, _P]
    lib.ga_remutate.restype = None
    lib.ga_remutate.argtypes = [_P, _LL, _LL, _P, _P, _P, _D, _P, _P]
    lib.ga_duplicates.restype = None
    lib.ga_duplicates.argtypes = [_LL, _LL, _LL, _P, _P, _LL, _P, _P]
    lib.ga_dedupe.restype = None
    lib.ga_dedupe.argtypes = [_P, _LL, _LL, _LL, _P, _P, _P, _D, _LL, _LL] + [_P] * 5
    return lib


MAX_UPPER = 2**31  # the draws here assume upper - 1 < 2^32 - 1 (numpy's 32-bit branch)


class Draws:
    """The compiled draws of one generator and gene layout (`upper`), or use `available`
    first: None where the library is missing or `upper` is out of the 32-bit branch."""

    def __init__(self, lib, rng: np.random.Generator, upper: np.ndarray):
        self.lib, self.rng = lib, rng
        self.upper = np.ascontiguousarray(upper, dtype=np.int64)
        self.n = self.upper.size
        self._bitgen = rng.bit_generator.ctypes.bit_generator.value
        self._lock = rng.bit_generator.lock

    @classmethod
    def available(cls, rng, upper) -> "Draws | None":
        upper = np.asarray(upper, dtype=np.int64)
        if upper.size == 0 or upper.min() < 1 or upper.max() >= MAX_UPPER:
            return None
        lib = library()
        return None if lib is None else cls(lib, rng, upper)

    def _work(self, p):
        return np.empty(2 * p * self.n + p), np.empty(2 * p * self.n + 2 * p, dtype=np.int64)

    def mutate(self, X, rate) -> np.ndarray:
        """`ga._mutate(X, upper, rate, rng)`: a mutated copy of X."""
        out = np.array(X, dtype=np.int64, order="C")
        d, i = self._work(out.shape[0])
        with self._lock:
            self.lib.ga_mutate(self._bitgen, out.shape[0], self.n, out.ctypes.data,
                               self.upper.ctypes.data, rate, d.ctypes.data, i.ctypes.data)
        return out

    def offspring(self, X, rate, crossover_rate) -> np.ndarray:
        """One generation's kids of the ranked population X (`ga._offspring_numpy`)."""
        X = np.ascontiguousarray(X, dtype=np.int64)
        p = X.shape[0]
        kids = np.empty_like(X)
        d, i = self._work(p)
        with self._lock:
            self.lib.ga_offspring(self._bitgen, p, self.n, X.ctypes.data,
                                  self.upper.ctypes.data, rate, crossover_rate,
                                  kids.ctypes.data, d.ctypes.data, i.ctypes.data)
        return kids

    def remutate(self, kids, dup, rate) -> None:
        """`ga._remutate_numpy(kids, dup, ...)` in place."""
        rows = np.flatnonzero(dup).astype(np.int64)
        k = rows.size
        d = np.empty(2 * k * self.n + k)
        i = np.empty(3 * k * self.n + k, dtype=np.int64)
        with self._lock:
            self.lib.ga_remutate(self._bitgen, k, self.n, rows.ctypes.data, kids.ctypes.data,
                                 self.upper.ctypes.data, rate, d.ctypes.data, i.ctypes.data)

    def duplicates(self, X, kids) -> np.ndarray:
        """Which kids equal a row of X or an earlier kid (`ga._duplicates_numpy`)."""
        X = np.ascontiguousarray(X, dtype=np.int64)
        kids = np.ascontiguousarray(kids, dtype=np.int64)
        slots = 1 << int(2 * (X.shape[0] + kids.shape[0])).bit_length()
        table = np.empty(slots, dtype=np.int64)
        dup = np.empty(kids.shape[0], dtype=bool)
        self.lib.ga_duplicates(X.shape[0], kids.shape[0], self.n, X.ctypes.data,
                               kids.ctypes.data, slots, table.ctypes.data, dup.ctypes.data)
        return dup

    def dedupe(self, X, kids, rate, rounds: int = 5) -> None:
        """run_ga's duplicate loop in place: up to `rounds` times `duplicates`, then
        `remutate` of those, until no kid duplicates (the same draws)."""
        X = np.ascontiguousarray(X, dtype=np.int64)
        k = kids.shape[0]
        slots = 1 << int(2 * (X.shape[0] + k)).bit_length()
        table = np.empty(slots, dtype=np.int64)
        dup = np.empty(k, dtype=bool)
        rows = np.empty(k, dtype=np.int64)
        d = np.empty(2 * k * self.n + k)
        i = np.empty(3 * k * self.n + k, dtype=np.int64)
        with self._lock:
            self.lib.ga_dedupe(self._bitgen, X.shape[0], k, self.n, X.ctypes.data,
                               kids.ctypes.data, self.upper.ctypes.data, rate, rounds, slots,
                               table.ctypes.data, dup.ctypes.data, rows.ctypes.data,
                               d.ctypes.data, i.ctypes.data)
