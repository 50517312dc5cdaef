"""Early stop of a loop-2 start whose IPOPT iterate is converging to an optimum an earlier
start of the same structure already found in the same NLP.

In the 3T3R example a quarter of the converged starts of the feasible structures end at an
optimum an earlier start had found (docs/performance.md "Issue 15: ... branch dupstop"),
most of them at a copy of it: the same robot with a joint axis reversed or a joint's zero
moved (other rho and window centres, the same objective values). IPOPT calls its
intermediate callback once per iteration (CasADi's nlpsol option `iteration_callback`, a
`casadi.Callback` whose inputs are nlpsol's outputs x, f, g, lam_x, lam_g, lam_p at the
current iterate; a non-zero return ends the solve with `User_Requested_Stop` and that
iterate). The callback is attached when an NLP is built (`callback`, in
`Loop2Problem._build`); what it compares with is set per IPOPT solve by `watching`
(thread-local: a process shares its solver objects).

The rule (`Watch`): stop when, for a known optimum of an NLP the solve's NLP covers
(`covers`: the same links, and a superset of its clearance rows; either det J sign), the iterate's constraint violation is at most TOL_VIOLATION, its objective within
TOL_OBJECTIVE (relative) of the optimum's, and either its design variables (rho and the
window centres, scaled by their bounds' widths) within TOL_DESIGN or its signature (the
magnitudes of the joint rates and lifted torques at the keypoints, which every copy of a
design shares) within TOL_SIGNATURE of the optimum's (max norms), in CONSECUTIVE iterations
in a row. The start is recorded as a duplicate of that optimum (kinematics/multistart.py:
status DUPLICATE with the optimum's x and objective, no candidate of its own), as it would
have been: optima whose objective values agree to multistart.DISTINCT are copies and only
the first is kept.

DUP_STOP switches the rule; off, no callback is attached and loop 2 runs as before.
"""

from __future__ import annotations

import contextlib
import threading
from dataclasses import dataclass

import casadi as ca
import numpy as np

DUP_STOP = False
TOL_DESIGN = 3e-2  # max |design - optimum's| / bound width
TOL_SIGNATURE = 0.1  # max ||qd| - |qd*|| / v_ref, ||tau| - |tau*|| / t_ref at the keypoints
TOL_OBJECTIVE = 1e-5  # |f - f*| <= TOL_OBJECTIVE * (1 + |f*|)
TOL_VIOLATION = 1e-4  # max constraint violation of the iterate (the NLP's rows)
CONSECUTIVE = 1
# instrumentation (benchmarks): called as OBSERVER(watch, x, f, g) at every iteration of every
# watched solve; the callbacks are attached while it is set at build time as well
OBSERVER = None


@dataclass(frozen=True)
class Optimum:
    key: object  # the NLP it was found in (`nlp_key`)
    x: np.ndarray  # the NLP vector (nx)
    objective: float
    start: int  # index of the start that found it


def nlp_key(p: np.ndarray, rows) -> tuple:
    """The NLP of one IPOPT solve: its links (the parameters p but the det J sign p[0]: a
    copy with one joint axis reversed has the other sign) and its clearance rows (`rows`:
    "full", or bool per row of a keypoint)."""
    return (np.asarray(p, float)[1:].tobytes(), rows)


def covers(step_key, optimum_key) -> bool:
    """An optimum found in the NLP `optimum_key` (or a copy of it) is a local optimum of the
    NLP `step_key`: the same links, and the step's rows include the optimum's (an accepted
    optimum keeps every clearance row: kinematics/activeset.py; more rows that hold at a
    local minimum leave it one)."""
    (p, rows), (p_o, rows_o) = step_key, optimum_key
    if p != p_o:
        return False
    if isinstance(rows, str) or isinstance(rows_o, str):
        return rows == "full"
    return bool(np.all(rows_o <= rows))


def design_scale(problem) -> np.ndarray:
    """The widths the design variables are scaled by: rho's bounds and the joint ranges (the
    window centres)."""
    width = np.concatenate([problem.rho_hi - problem.rho_lo, problem.q_hi - problem.q_lo])
    return np.maximum(np.asarray(width, float), 1e-9)


def signature_index(problem) -> np.ndarray:
    """Where in x the joint rates and the lifted torques at the keypoints are (scaled by
    their references): their magnitudes are the same for every copy of a design (a joint's
    axis reversed, its zero moved, the base yaw turned by 2 pi)."""
    n, start = problem.n, problem.chain.n_rho + problem.n
    per_kp = np.concatenate([np.arange(n, 2 * n), np.arange(3 * n, 4 * n)])
    return (start + 4 * n * np.arange(problem.m)[:, None] + per_kp[None, :]).ravel()


class Watch:
    """One IPOPT solve's view of the known optima of its NLP (`targets`), with the NLP's
    row bounds, the scale of the design variables and where the signature is."""

    def __init__(self, targets, lbg, ubg, scale: np.ndarray, sig: np.ndarray,
                 stop: bool = True):
        self.targets = list(targets)
        self.lbg, self.ubg = np.asarray(lbg, float), np.asarray(ubg, float)
        self.scale, self.sig = np.asarray(scale, float), np.asarray(sig)
        self._design = [t.x[:self.scale.size] for t in self.targets]
        self._sig = [np.abs(t.x[self.sig]) for t in self.targets]
        self.stop = stop
        self.matched: Optimum | None = None
        self._run = 0

    def violation(self, g) -> float:
        with np.errstate(invalid="ignore"):
            viol = float(np.max(np.maximum(self.lbg - g, g - self.ubg), initial=0.0))
        return viol if np.isfinite(viol) else np.inf

    def distances(self, x, f) -> list[tuple[float, float, float]]:
        """Per target: (scaled design distance, signature distance, relative objective
        gap)."""
        nd, sig = self.scale.size, np.abs(x[self.sig])
        return [(float(np.max(np.abs(x[:nd] - d) / self.scale)),
                 float(np.max(np.abs(sig - s), initial=0.0)),
                 abs(f - t.objective) / (1 + abs(t.objective)))
                for t, d, s in zip(self.targets, self._design, self._sig)]

    def __call__(self, x, f, g) -> bool:
        """True: stop (the iterate is at a known optimum)."""
        if OBSERVER is not None:
            OBSERVER(self, x, f, g)
        if not (self.stop and self.targets):
            return False
        hit = None
        # the objective first (a scalar: most iterations end here), then the rest
        near = [k for k, t in enumerate(self.targets)
                if abs(f - t.objective) <= TOL_OBJECTIVE * (1 + abs(t.objective))]
        if near and self.violation(g) <= TOL_VIOLATION:
            nd, sig = self.scale.size, np.abs(x[self.sig])
            for k in near:
                if np.max(np.abs(x[:nd] - self._design[k]) / self.scale) <= TOL_DESIGN or \
                        np.max(np.abs(sig - self._sig[k]), initial=0.0) <= TOL_SIGNATURE:
                    hit = self.targets[k]
                    break
        self._run = self._run + 1 if hit is not None else 0
        if self._run >= CONSECUTIVE:
            self.matched = hit
            return True
        return False


_local = threading.local()


class _Iterates(ca.Callback):
    """IPOPT's intermediate callback for NLPs of nx variables and ng rows: hands x, f, g to
    the thread's current `Watch` (none: go on)."""

    def __init__(self, nx: int, ng: int):
        ca.Callback.__init__(self)
        self.nx, self.ng = nx, ng
        self.construct(f"loop2_iterates_{nx}_{ng}", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_sparsity_in(self, i):
        name = ca.nlpsol_out(i)
        if name == "x":
            return ca.Sparsity.dense(self.nx)
        if name == "f":
            return ca.Sparsity.scalar()
        if name == "g":
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)  # multipliers: not read

    def has_eval_buffer(self):
        return True

    def eval_buffer(self, arg, res):
        """The inputs as raw buffers (valid during the call; a DM-to-numpy conversion of x
        and g cost ~0.4 ms per iteration, more than a SCARA structure's iteration saved)."""
        watch = getattr(_local, "watch", None)
        stop = False
        if watch is not None:
            x = np.frombuffer(arg[0], dtype=np.float64)
            f = float(np.frombuffer(arg[1], dtype=np.float64)[0])
            g = np.frombuffer(arg[2], dtype=np.float64)
            stop = watch(x, f, g)
        np.frombuffer(res[0], dtype=np.float64)[0] = 1.0 if stop else 0.0
        return 0


_callbacks: dict[tuple[int, int], _Iterates] = {}
_callbacks_lock = threading.Lock()


def callback(nx: int, ng: int) -> dict:
    """The nlpsol options that attach the callback to an NLP of nx variables and ng rows
    (empty when DUP_STOP is off and nothing observes). One callback object per size, kept
    for the process's life (the solvers hold it)."""
    if not (DUP_STOP or OBSERVER is not None):
        return {}
    with _callbacks_lock:
        cb = _callbacks.get((nx, ng))
        if cb is None:
            cb = _callbacks[(nx, ng)] = _Iterates(nx, ng)
    return {"iteration_callback": cb}


@contextlib.contextmanager
def watching(watch: Watch | None):
    """Within the block, this thread's IPOPT solves report to `watch`."""
    before = getattr(_local, "watch", None)
    _local.watch = watch
    try:
        yield watch
    finally:
        _local.watch = before
