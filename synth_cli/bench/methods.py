"""The compared methods. Each one turns k deltas into the k torque trajectories.

`method.bind(deltas)` does the untimed preparation (output buffers, pointer binding) and
returns the timed callable; `method.torques(deltas)` returns the result as (k, N, n) for the
agreement check. What a timed call contains:

- invdyn: per delta one compiled call of Newton-Euler over the whole trajectory (delta shared,
  or beta = K delta with the base-parameter Newton-Euler, whichever is faster for the robot);
- regmult: the regressor stack once, then per delta beta = K delta and the product with it;
- regmult_batched: the regressor stack once, then B = K D for all deltas and one matrix-matrix
  product (per joint in the non-zero layout), chunked when the output block would be huge;
- pinocchio: per delta the inertias from delta, then `pin.rnea` looped over the samples.
"""

from __future__ import annotations


import numpy as np

from ..errors import SolveError
from .pinref import PinocchioChain
from .problem import Problem, StackLayout

MAX_CHUNK_BYTES = 256 * 2**20
BLOCK_BYTES = 2**20  # stack and output per sample block: half of a 2 MiB L2 cache
MIN_BLOCK = 16


def _inputs(p: Problem):
    k = p.kernels
    return [p.q, p.qd, p.qdd, k.rho, p.gravity_mps2]


class _Method:
    """bind(deltas) -> timed callable with .result() -> torques (k, N, n)."""

    name = ""

    def bind(self, deltas):
        raise NotImplementedError

    def torques(self, deltas) -> np.ndarray:
        run = self.bind(deltas)
        run()
        return run.result()


class InvDyn(_Method):
    name = "invdyn"

    def __init__(self, problem: Problem, variant: str = "delta"):
        if variant not in ("delta", "beta"):
            raise ValueError(f"invdyn variant {variant!r}")
        self.p, self.variant = problem, variant
        k = problem.kernels
        self.f = k.invdyn if variant == "delta" else k.invdyn_beta
        self.K = k.base.K

    def bind(self, deltas):
        deltas = np.ascontiguousarray(deltas, dtype=float)
        out = np.empty((len(deltas), self.p.n_samples, self.p.n))
        first = deltas[0] if self.variant == "delta" else self.K @ deltas[0]
        call = self.f.bind([*_inputs(self.p), first], [out[0]])
        if self.variant == "delta":
            def run():
                for j in range(len(deltas)):
                    call.rebind(5, deltas[j], 0, out[j])
                    call()
        else:
            beta = np.empty(self.K.shape[0])
            call.rebind(5, beta)

            def run():
                for j in range(len(deltas)):
                    np.matmul(self.K, deltas[j], out=beta)
                    call.rebind(out=0, buffer=out[j])
                    call()
        run.result = lambda: out
        return run


class _Stack:
    """The regressor stack of one trajectory in one layout, and beta = K delta per block."""

    def __init__(self, problem: Problem, layout: StackLayout):
        k = problem.kernels
        self.p, self.layout = problem, layout
        n_s, n = problem.n_samples, problem.n
        if layout is StackLayout.DENSE:
            self.f = k.regressor_dense
            self.bufs = self.f.out_arrays(n_s)                       # (N, n, dim beta)
            self.blocks = [self.bufs[0].reshape(n_s * n, -1)]         # (N n, dim beta), no copy
            self.K = k.base.K
            self.offsets = [(0, k.base.n_beta)]
        else:
            self.f = k.regressor_nonzero
            self.bufs = self.f.out_arrays(n_s)                       # n x (N, 1, nz_i)
            self.blocks = [b.reshape(n_s, -1) for b in self.bufs]     # n x (N, nz_i)
            cols = k.nonzero_columns
            self.K = k.base.K[np.concatenate(cols)]                   # (sum nz, 10 n)
            ends = np.cumsum([len(c) for c in cols])
            self.offsets = list(zip(np.r_[0, ends[:-1]], ends))
        self.rows_per_sample = n if layout is StackLayout.DENSE else 1
        self.entries_per_sample = sum(b.shape[1] for b in self.blocks) * self.rows_per_sample
        self.compute = self.f.bind(_inputs(problem), self.bufs)

    def sample_blocks(self, block: int):
        """[(s0, s1, compute samples s0..s1 of the stack)], blocks of `block` samples."""
        p, out = self.p, []
        for s0 in range(0, p.n_samples, block):
            s1 = min(p.n_samples, s0 + block)
            args = [p.q[s0:s1], p.qd[s0:s1], p.qdd[s0:s1], p.kernels.rho, p.gravity_mps2]
            out.append((s0, s1, self.f.bind(args, [b[s0:s1] for b in self.bufs])))
        return out


class RegMult(_Method):
    name = "regmult"

    def __init__(self, problem: Problem, layout: StackLayout = StackLayout.JOINT_NONZERO):
        self.p, self.layout = problem, layout

    def bind(self, deltas):
        deltas = np.ascontiguousarray(deltas, dtype=float)
        st = _Stack(self.p, self.layout)
        n_s, n = self.p.n_samples, self.p.n
        beta = np.empty(st.K.shape[0])
        betas = [beta[a:b] for a, b in st.offsets]
        if self.layout is StackLayout.DENSE:
            out = np.empty((len(deltas), n_s * n))
            outs = [[out[j]] for j in range(len(deltas))]
        else:
            out = np.empty((len(deltas), n, n_s))
            outs = [list(out[j]) for j in range(len(deltas))]
        pairs = list(zip(st.blocks, betas))

        def run():
            st.compute()
            for j in range(len(deltas)):
                np.matmul(st.K, deltas[j], out=beta)
                for (block, b), o in zip(pairs, outs[j]):
                    np.matmul(block, b, out=o)
        if self.layout is StackLayout.DENSE:
            run.result = lambda: out.reshape(len(deltas), n_s, n)
        else:
            run.result = lambda: out.transpose(0, 2, 1)
        return run


class RegMultBatched(_Method):
    """Sample-blocked: the stack is computed block by block (`block_bytes` of stack and output
    per block, so both stay in the L2 cache) and each block is multiplied at once; the whole
    stack is still computed exactly once and kept."""

    name = "regmult_batched"

    def __init__(self, problem: Problem, layout: StackLayout = StackLayout.JOINT_NONZERO,
                 max_chunk_bytes: int = MAX_CHUNK_BYTES, block_bytes: int | None = BLOCK_BYTES):
        self.p, self.layout = problem, layout
        self.max_chunk_bytes, self.block_bytes = max_chunk_bytes, block_bytes

    def bind(self, deltas):
        deltas = np.ascontiguousarray(deltas, dtype=float)
        st = _Stack(self.p, self.layout)
        n_s, n, k = self.p.n_samples, self.p.n, len(deltas)
        width = max(1, min(k, self.max_chunk_bytes // (8 * n_s * n)))
        per_sample = 8 * (st.entries_per_sample + n * width)
        block = n_s if self.block_bytes is None else \
            int(min(n_s, max(MIN_BLOCK, self.block_bytes // per_sample)))
        r = st.rows_per_sample
        chunks, products = [], []
        for c0 in range(0, k, width):
            c1 = min(k, c0 + width)
            bmat = np.empty((st.K.shape[0], c1 - c0))
            rows = [bmat[a:b] for a, b in st.offsets]
            out = np.empty((n_s * n, c1 - c0) if self.layout is StackLayout.DENSE
                           else (n, n_s, c1 - c0))
            outs = [out] if self.layout is StackLayout.DENSE else list(out)
            chunks.append((deltas[c0:c1].T, bmat, out))
            products.append(list(zip(st.blocks, rows, outs)))
        plan = [(call, [(blk[s0 * r:s1 * r], rows, o[s0 * r:s1 * r])
                        for triples in products for blk, rows, o in triples])
                for s0, s1, call in st.sample_blocks(block)]

        def run():
            for dt, bmat, _ in chunks:
                np.matmul(st.K, dt, out=bmat)
            for call, triples in plan:
                call()
                for blk, rows, o in triples:
                    np.matmul(blk, rows, out=o)

        def result():
            parts = []
            for *_, out in chunks:
                if self.layout is StackLayout.DENSE:
                    parts.append(out.reshape(n_s, n, -1).transpose(2, 0, 1))
                else:
                    parts.append(out.transpose(2, 1, 0))
            return np.concatenate(parts, axis=0)
        run.result = result
        run.block = block
        return run


class Pinocchio(_Method):
    name = "pinocchio"

    def __init__(self, problem: Problem):
        k = problem.kernels
        self.p = problem
        self.chain = PinocchioChain(k.chain, k.rho, problem.gravity_mps2, k.delta0)
        self.rows = (list(problem.q), list(problem.qd), list(problem.qdd))

    def bind(self, deltas):
        deltas = np.ascontiguousarray(deltas, dtype=float)
        out = np.empty((len(deltas), self.p.n_samples, self.p.n))

        def run():
            for j in range(len(deltas)):
                self.chain.set_delta(deltas[j])
                self.chain.rnea_loop(*self.rows, out[j])
        run.result = lambda: out
        return run


def relative_deviation(a, ref) -> float:
    """max |a - ref| / max |ref| over all deltas, samples and joints."""
    a, ref = np.asarray(a), np.asarray(ref)
    if a.shape != ref.shape:
        raise SolveError(f"torque arrays of shapes {a.shape} and {ref.shape} differ")
    return float(np.abs(a - ref).max() / max(np.abs(ref).max(), 1e-300))
