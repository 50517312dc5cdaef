"""The tool-point deflection of many drive-train designs along one trajectory.

Per sample t and design p (docs/drivetrain.md):

    gears:  dq_j = -phi_j(tau_j),  dx_gear = J_v(q) dq           (phi: `curve.gear_twist`)
    links:  dx_link = sum_i T_i(t) [ 1/(E A_i) H_ax,i(t) + 1/(E I_i) H_b,i(t) ] c

where tau = Phi_c(t) c are the joint torques (affine in the design quantities c), H_k,i(t) c is
the tip twist of tube i per unit scalar (its loads come from the joint-wrench regressor: the
wrench through joint i minus the tube's own load, carried at its tip, plus the tube's own
distributed load; `beam`), and T_i(t) carries a tip twist (d, theta) to the tool point:
d + theta x (p_tool - p_tip). Torsion rides on 1/(E I) as 1/(G J) = (E / 2 G) / (E I).
The payload-induced part is the difference with the payload's share of the loads removed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .beam import distributed_bases, root_shift, tip_bases, tip_compliance
from .curve import (curve_coefficients, gear_tangent_stiffness, twist_bounds, twist_from,
                    twist_into)
from .fused import gear_pass as fused_gear_pass
from .fused import kernel as fused_kernel
from .kinematics import trajectory_kinematics


@dataclass(frozen=True)
class TubeLoad:
    """link: 0-based link carrying the tube (frame link + 1); rot: rows (axis, e1, e2) in the
    link frame; length in m; own_cols: the columns of c that are this tube's own mass terms."""

    link: int
    rot: np.ndarray
    length: float
    own_cols: tuple[int, ...]


@dataclass(frozen=True, eq=False)
class Deflection:
    """Tool-point displacements (N, 3, P): gear and link parts, with and without payload."""

    gear: np.ndarray
    link: np.ndarray
    gear_payload: np.ndarray | None = None
    link_payload: np.ndarray | None = None
    torque: np.ndarray | None = None     # (N, n, P) joint torques used

    @property
    def total(self) -> np.ndarray:
        return self.gear + self.link

    @property
    def payload(self) -> np.ndarray | None:
        return None if self.gear_payload is None else self.gear_payload + self.link_payload


def _skew_rows(r):
    """(N, 3) -> (N, 3, 3) cross-product matrices."""
    z = np.zeros(r.shape[0])
    return np.stack([np.stack([z, -r[:, 2], r[:, 1]], -1), np.stack([r[:, 2], z, -r[:, 0]], -1),
                     np.stack([-r[:, 1], r[:, 0], z], -1)], 1)


class ToolDeflection:
    """Precomputes everything fixed by one kinematic design: built once per regressor stack.

    stack: the RegressorStack; aug (10 n, n_cc): delta = aug @ c for every design (c's last
    entry is 1 for the constant part); tubes: TubeLoad per tube; youngs_pa, shear_pa: the tube
    material; payload_delta (10 n) or None: the payload's share of the constant part.
    """

    def __init__(self, stack, aug, tubes, youngs_pa, shear_pa, payload_delta=None,
                 dtype="float64"):
        self.dtype = np.dtype(dtype)
        self.n, self.n_samples = stack.n, stack.n_samples
        self.tubes = tuple(tubes)
        self.youngs, self.shear = float(youngs_pa), float(shear_pa)
        self.kin = trajectory_kinematics(stack.chain, stack.rho, stack.q)
        beta = stack.K @ aug
        phi_c = stack.phi_beta @ beta                               # N x n x n_cc
        self.n_cc = aug.shape[1]
        self.phi_c = np.ascontiguousarray(phi_c.reshape(-1, self.n_cc), dtype=self.dtype)
        self.jv = self.kin.jv.astype(self.dtype)
        has_pl = payload_delta is not None and np.any(payload_delta)
        self.tau_payload = (stack.phi_beta @ (stack.K @ payload_delta)) if has_pl else None
        self.transport = []
        self.q_link, self.cols = [], []
        pl_cols = []
        for tube in self.tubes:
            t_i = self._transport(tube)
            self.transport.append(t_i)
            h = self._tip_twists(stack, aug, tube)                   # 2 x N x 6 x n_cc
            q = np.einsum("tab,ktbc->ktac", t_i, h)                  # 2 x N x 3 x n_cc
            cols = np.flatnonzero(np.any(q != 0, axis=(0, 1, 2)))
            self.cols.append(cols)
            self.q_link.append(np.ascontiguousarray(
                q[:, :, :, cols].reshape(2, -1, cols.size), dtype=self.dtype))
            if has_pl:
                hp = self._tip_twists(stack, payload_delta[:, None], tube, own=False)
                pl_cols.append(np.einsum("tab,ktbc->ktac", t_i, hp)[..., 0])   # 2 x N x 3
        # all tubes side by side: (N, 3, sum 2 k_i), columns (ax cols of tube 0, bend cols of
        # tube 0, ax cols of tube 1, ...); a design block multiplies it with the matching
        # stack of c rows scaled by 1/(EA), 1/(EI) (`_link_rhs`), one product for all tubes
        parts = [q.reshape(2, self.n_samples, 3, -1) for q in self.q_link]
        self.q_link_all = (np.ascontiguousarray(np.concatenate(
            [np.concatenate([q[0], q[1]], axis=2) for q in parts], axis=2))
            if parts else np.zeros((self.n_samples, 3, 0), dtype=self.dtype))
        # 3N x 2 n_tubes: columns (1/(EA) of each tube, then 1/(EI) of each tube)
        self.q_payload = (np.ascontiguousarray(np.stack(pl_cols, 1).reshape(
            2 * len(self.tubes), -1).T, dtype=self.dtype) if has_pl and pl_cols else None)
        self.q_payload_t = (None if self.q_payload is None
                            else self.q_payload.reshape(self.n_samples, 3, -1))

    # -- precomputation -------------------------------------------------------------------
    def _transport(self, tube: TubeLoad) -> np.ndarray:
        """(N, 3, 6): tube-frame tip twist (d, theta) -> tool-point displacement (world)."""
        f = self.kin.frames[:, tube.link + 1]
        rot_w = f[:, :3, :3] @ tube.rot.T
        tip = f[:, :3, 3] + rot_w[:, :, 0] * tube.length
        r = self.kin.tool - tip
        return np.concatenate([rot_w, -_skew_rows(r) @ rot_w], axis=2)

    def _tip_twists(self, stack, aug, tube: TubeLoad, own=True) -> np.ndarray:
        """(2, N, 6, k): tip twist in the tube frame per unit 1/(EA) and per unit 1/(EI)."""
        i = tube.link
        rows = stack.phi_wrench[:, 6 * i:6 * i + 6]
        w = rows @ aug                                               # wrench through joint i
        own_w = np.zeros_like(w)
        if own and tube.own_cols:
            cols = list(tube.own_cols)
            own_w[..., cols] = rows[:, :, 10 * i:10 * i + 10] @ aug[10 * i:10 * i + 10, cols]
        r6 = np.kron(np.eye(2), tube.rot)
        y_tip = -(r6 @ (w - own_w))                                  # loads on the tube
        y_own = -(r6 @ own_w)
        ratio = self.youngs / (2 * self.shear)
        b_ax, b_bend, b_tor = tip_bases(tube.length)
        d_ax, d_bend, d_tor = distributed_bases(tube.length)
        s = root_shift(tube.length)
        out = []
        for tip, dist in ((b_ax, d_ax), (b_bend + ratio * b_tor, d_bend + ratio * d_tor)):
            out.append((tip @ s) @ y_tip + dist @ y_own)
        return np.stack(out)

    # -- evaluation -----------------------------------------------------------------------
    def evaluate(self, c, curves, inv_ea, inv_ei, payload: bool = True) -> Deflection:
        """c (n_cc, P); curves: (t1, t2, k1, k2, k3), each (n, P); inv_ea, inv_ei (n_tubes, P):
        1 / (E A) and 1 / (E I) of each tube."""
        n_t, n = self.n_samples, self.n
        p = c.shape[1]
        cd = np.asarray(c, dtype=self.dtype)
        tau = (self.phi_c @ cd).reshape(n_t, n, p)
        coef = self._coefficients(curves)
        dq = twist_from(tau, coef)
        gear = -(self.jv @ dq)
        link = (self.q_link_all.reshape(3 * n_t, -1) @ self._link_rhs(cd, inv_ea, inv_ei)
                ).reshape(n_t, 3, p)
        gear_pl = link_pl = None
        if payload:
            if self.tau_payload is None:
                gear_pl = np.zeros_like(gear)
                link_pl = np.zeros_like(link)
            else:
                dq0 = twist_from(tau - self.tau_payload[:, :, None], coef)
                gear_pl = -(self.jv @ (dq - dq0))
                if self.tubes:
                    s = np.concatenate([inv_ea, inv_ei], 0).astype(self.dtype)  # 2 m x P
                    link_pl = (self.q_payload @ s).reshape(n_t, 3, p)
                else:
                    link_pl = np.zeros_like(link)
        return Deflection(gear, link, gear_pl, link_pl, tau)

    def worst(self, c, curves, inv_ea, inv_ei, payload: bool = False, block: int = 128,
              torques=None, sub: int = 32, fused: bool | None = None):
        """max over samples of |dx_total| and (payload=True) of |dx_payload|, (P,) each: the
        same arithmetic as `evaluate`, sample block by sample block so the working arrays stay
        in cache (the loop-3 path). torques: optional (rows (n, R, P), row_of (N, n), row_sign
        (N, n)), the joint torques already formed elsewhere: tau[t, j] = row_sign[t, j]
        rows[j, row_of[t, j]] (gathered instead of a second product).

        The products (link terms, torques without `torques`) go block by block (`block`
        samples: BLAS sums in an order that depends on the block's size, so it stays the
        same), the elementwise gear curve and J(t) products in sub-blocks of `sub` samples
        (measured fastest: the curve's operands stay in L2). Bit-identical to the plain form:
        the gear curve is odd and a sign flip is exact in every operation, so
        phi(s x) = s phi(x) and J (s phi(x)) = (J s) phi(x); the gathered rows x go through
        the curve unsigned and the signs ride on J and on the payload torques (`_signed`).

        fused: the gear part, J(t) products and maxima in one compiled pass (`fused`; None:
        when the kernel is available), else numpy."""
        n_t, n = self.n_samples, self.n
        p = c.shape[1]
        dt = self.dtype
        cd = np.asarray(c, dtype=dt)
        block = max(1, min(block, n_t))
        fn = fused_kernel() if fused is None or fused else None
        if fused and fn is None:
            raise RuntimeError("the tool-deflection kernel is not available")
        if fn is not None:
            return self._worst_fused(fn[dt], cd, curves, inv_ea, inv_ei, payload, block,
                                     torques)
        sub = max(1, min(sub, block))
        bounds = twist_bounds(self._coefficients(curves), (sub, n, p))
        rhs, payload, s_pl, phi, rows, jv_all, tp_all, flat = self._pass_inputs(
            cd, inv_ea, inv_ei, payload, torques)
        q_all = self.q_link_all
        if payload:
            tp_all = tp_all.astype(dt)[:, :, None]
        x_b = np.empty((block, n, p), dt)
        dq_b, tmp_b, x2_b, dq2_b = (np.empty((sub, n, p), dt) for _ in range(4))
        dx_b, pl_b = np.empty((block, 3, p), dt), np.zeros((block, 3, p), dt)
        g_b = np.empty((sub, 3, p), dt)
        best = np.zeros(p, dtype=dt)
        best_pl = np.zeros(p, dtype=dt)
        for a in range(0, n_t, block):
            b = min(a + block, n_t)
            k = b - a
            dx, pl = dx_b[:k], pl_b[:k]
            if torques is None:
                x = np.matmul(phi[a:b].reshape(-1, self.n_cc), cd, out=x_b[:k].reshape(-1, p))
            else:                     # (take with out= measured twice as slow as without)
                x = np.take(rows, flat[a:b].reshape(-1), axis=0)
            x = x.reshape(k, n, p)
            np.matmul(q_all[a:b].reshape(3 * k, -1), rhs, out=dx.reshape(3 * k, p))
            if payload and self.tubes:
                np.matmul(self.q_payload_t[a:b].reshape(-1, s_pl.shape[0]), s_pl,
                          out=pl.reshape(3 * k, p))
            for u in range(0, k, sub):
                v = min(u + sub, k)
                m = v - u
                xs, dq, tmp, g = x[u:v], dq_b[:m], tmp_b[:m], g_b[:m]
                twist_into(xs, bounds, dq, tmp)
                jv = jv_all[a + u:a + v]
                np.matmul(jv, dq, out=g)
                dx[u:v] -= g
                if payload:
                    x2 = np.subtract(xs, tp_all[a + u:a + v], out=x2_b[:m])
                    dq -= twist_into(x2, bounds, dq2_b[:m], tmp)
                    np.matmul(jv, dq, out=g)
                    np.negative(g, out=g)
                    if self.tubes:
                        g += pl[u:v]                  # -(J dq) + link part, as in `evaluate`
                    pl[u:v] = g
            np.maximum(best, np.einsum("tap,tap->tp", dx, dx).max(axis=0), out=best)
            if payload:
                np.maximum(best_pl, np.einsum("tap,tap->tp", pl, pl).max(axis=0), out=best_pl)
        out = np.sqrt(best.astype(np.float64))
        return (out, np.sqrt(best_pl.astype(np.float64))) if payload else (out, None)

    def _worst_fused(self, fn, cd, curves, inv_ea, inv_ei, payload, block, torques):
        """`worst` with the gear part in the compiled kernel (`fused.gear_pass`); the products
        as in the numpy path (same blocks, so the same sums)."""
        n_t, n, p, dt = self.n_samples, self.n, cd.shape[1], self.dtype
        coef = np.ascontiguousarray(np.concatenate(self._coefficients(curves)), dtype=dt)
        rhs, payload, s_pl, phi, rows, jv_all, tp_all, flat = self._pass_inputs(
            cd, inv_ea, inv_ei, payload, torques)
        q_all = self.q_link_all
        if torques is None:
            x_b = np.empty((block * n, p), dt)
            local = np.arange(block * n, dtype=np.int64).reshape(block, n)
        else:
            rows = np.ascontiguousarray(rows, dtype=dt)
        jv_all = np.ascontiguousarray(jv_all, dtype=dt)
        tp_all = np.ascontiguousarray(tp_all, dtype=dt) if payload else None
        dx_b, pl_b = np.empty((block, 3, p), dt), np.zeros((block, 3, p), dt)
        work = np.empty(6 * p, dt)
        best = np.zeros(p, dtype=dt)
        best_pl = np.zeros(p, dtype=dt) if payload else None
        for a in range(0, n_t, block):
            b = min(a + block, n_t)
            k = b - a
            dx, pl = dx_b[:k], pl_b[:k]
            if torques is None:
                x = np.matmul(phi[a:b].reshape(-1, self.n_cc), cd, out=x_b[:k * n])
                idx = local[:k]
            else:
                x, idx = rows, flat[a:b]
            np.matmul(q_all[a:b].reshape(3 * k, -1), rhs, out=dx.reshape(3 * k, p))
            if payload and self.tubes:
                np.matmul(self.q_payload_t[a:b].reshape(-1, s_pl.shape[0]), s_pl,
                          out=pl.reshape(3 * k, p))
            fused_gear_pass(fn, x, idx, jv_all[a:b], tp_all[a:b] if payload else None, coef,
                            dx, pl if payload else None, best, best_pl, work)
        out = np.sqrt(best.astype(np.float64))
        return (out, np.sqrt(best_pl.astype(np.float64))) if payload else (out, None)

    def _pass_inputs(self, cd, inv_ea, inv_ei, payload, torques):
        """What both paths of `worst` start from: (link right-hand side, payload on, payload
        link compliances or None, phi or None, torque rows or None, J_v, payload torques,
        flat row index or None); with `torques` the signs ride on J_v and tau_payload."""
        n_t, n, p = self.n_samples, self.n, cd.shape[1]
        rhs = self._link_rhs(cd, inv_ea, inv_ei)
        payload = payload and self.tau_payload is not None
        s_pl = (np.concatenate([inv_ea, inv_ei], 0).astype(self.dtype)
                if payload and self.tubes else None)
        if torques is None:
            return (rhs, payload, s_pl, self.phi_c.reshape(n_t, n, self.n_cc), None, self.jv,
                    self.tau_payload, None)
        rows, row_of, row_sign = torques
        rows = rows.reshape(-1, p)
        jv_all, tp_all, flat = self._signed(row_of, row_sign, rows.shape[0] // n)
        return rhs, payload, s_pl, None, rows, jv_all, tp_all, flat

    def _signed(self, row_of, row_sign, n_rows):
        """(J_v row_sign, row_sign tau_payload, flat row index j R + row_of) for one
        (row_of, row_sign) pair, kept for the next call with the same arrays."""
        key = (id(row_of), id(row_sign), n_rows)
        hit = getattr(self, "_signed_cache", None)
        if hit is not None and hit[0] == key and hit[1] is row_of and hit[2] is row_sign:
            return hit[3]
        sign = np.asarray(row_sign)
        jv = np.ascontiguousarray(self.jv * sign[:, None, :].astype(self.dtype))
        tp = None if self.tau_payload is None else sign * self.tau_payload
        flat = np.ascontiguousarray(np.arange(self.n)[None, :] * n_rows + row_of)
        self._signed_cache = (key, row_of, row_sign, (jv, tp, flat))
        return jv, tp, flat

    def _coefficients(self, curves):
        t1, t2, d1, d2, s3 = curve_coefficients(*[np.asarray(x, dtype=np.float64)
                                                  for x in curves])
        return [np.asarray(x, dtype=self.dtype)[None] for x in (t1, t2, d1, d2, s3)]

    def _link_rhs(self, cd, inv_ea, inv_ei):
        """The rows of c each tube's link matrix uses, scaled by its 1/(EA) and 1/(EI)."""
        rows = []
        for m, cols in enumerate(self.cols):
            cc = cd[cols]
            rows += [cc * np.asarray(inv_ea[m], dtype=self.dtype),
                     cc * np.asarray(inv_ei[m], dtype=self.dtype)]
        return np.concatenate(rows, 0) if rows else np.zeros((0, cd.shape[1]), self.dtype)

    def tool_compliance(self, sample: int, tau, curve, inv_ea, inv_ei) -> np.ndarray:
        """3 x 3 translational tool compliance of one design at one sample (m/N): the gears at
        their tangent stiffness there, the tubes' tip compliances carried to the tool point."""
        k = gear_tangent_stiffness(np.asarray(tau), *[np.asarray(x) for x in curve])
        jv = self.kin.jv[sample]
        c = (jv / k) @ jv.T
        ratio = self.youngs / (2 * self.shear)
        for m, tube in enumerate(self.tubes):
            ei = 1 / inv_ei[m]
            ct = tip_compliance(tube.length, 1 / inv_ea[m], ei, ei / ratio)
            t_i = self.transport[m][sample]
            c = c + t_i @ ct @ t_i.T
        return c

