"""Named CasADi functions of one chain, built once.

Inputs, by name: q, qd, qdd (n), rho (dim rho, in `Chain.params` order), g (gravity in the world
frame, 3), delta (10 n). Outputs: see `ChainModel`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca

from ..chain import Chain, JointType
from .mdh import homogeneous, link_transforms, placement_transform
from .rnea import newton_euler


@dataclass(frozen=True)
class Symbols:
    q: ca.SX
    qd: ca.SX
    qdd: ca.SX
    rho: ca.SX
    g: ca.SX
    delta: ca.SX


class ChainModel:
    """Symbolic kinematics and dynamics of a chain; every function is built on first use.

    fk:        (q, rho) -> T_frames (4 x 4(n+1): world frames 0..n side by side), T_ee (4 x 4)
    jacobian:  (q, rho) -> J (6 x n, [v; w] of the end-effector origin in the world frame)
    jdot_qd:   (q, qd, rho) -> Jd_qd (6), the time derivative of J times qd
    invdyn:    (q, qd, qdd, rho, g, delta) -> tau (n)
    regressor: (q, qd, qdd, rho, g) -> Phi (n x 10n), tau = Phi delta
    wrench:    (q, qd, qdd, rho, g, delta) -> w (6n: f_1, m_1, ..., f_n, m_n, each in frame i)
    wrench_regressor: (q, qd, qdd, rho, g) -> Phi_w (6n x 10n)
    """

    def __init__(self, chain: Chain):
        self.chain = chain
        n = chain.n
        self.n = n
        self.sym = Symbols(q=ca.SX.sym("q", n), qd=ca.SX.sym("qd", n), qdd=ca.SX.sym("qdd", n),
                           rho=ca.SX.sym("rho", chain.n_rho), g=ca.SX.sym("g", 3),
                           delta=ca.SX.sym("delta", 10 * n))
        self._rho = {name: self.sym.rho[k] for k, name in enumerate(chain.params)}

    # -- expressions ---------------------------------------------------------------------
    @cached_property
    def _transforms(self):
        return link_transforms(self.chain, self.sym.q, self._rho)

    @cached_property
    def _world_frames(self):
        rot, p = placement_transform(self.chain.base, self._rho)
        frames = [(rot, p)]
        for r_i, p_i in self._transforms:
            frames.append((rot @ r_i, p + rot @ p_i))
            rot, p = frames[-1]
        return frames

    @cached_property
    def _ee(self):
        rot_n, p_n = self._world_frames[-1]
        r_e, p_e = placement_transform(self.chain.ee, self._rho)
        return rot_n @ r_e, p_n + rot_n @ p_e

    @cached_property
    def jacobian_expr(self) -> ca.SX:
        _, p_e = self._ee
        cols = []
        for i, joint in enumerate(self.chain.joints):
            rot_i, p_i = self._world_frames[i + 1]
            z = rot_i[:, 2]
            if joint.type is JointType.R:
                cols.append(ca.vertcat(ca.cross(z, p_e - p_i), z))
            else:
                cols.append(ca.vertcat(z, ca.SX.zeros(3)))
        return ca.horzcat(*cols)

    @cached_property
    def _dynamics(self):
        s = self.sym
        rot0, _ = placement_transform(self.chain.base, self._rho)
        g0 = rot0.T @ s.g
        types = [j.type for j in self.chain.joints]
        return newton_euler(types, self._transforms, s.qd, s.qdd, g0, s.delta)

    @cached_property
    def tau_expr(self) -> ca.SX:
        return self._dynamics[0]

    @cached_property
    def wrench_expr(self) -> ca.SX:
        return ca.vertcat(*[ca.vertcat(f, m) for f, m in self._dynamics[1]])

    @cached_property
    def regressor_expr(self) -> ca.SX:
        return ca.jacobian(self.tau_expr, self.sym.delta)

    # -- functions -----------------------------------------------------------------------
    def _function(self, name, inputs, outputs) -> ca.Function:
        s = self.sym
        ins = [getattr(s, k) for k in inputs]
        return ca.Function(f"{self.chain.name}_{name}", ins, [o for _, o in outputs],
                           list(inputs), [k for k, _ in outputs])

    @cached_property
    def fk(self) -> ca.Function:
        frames = ca.horzcat(*[homogeneous(r, p) for r, p in self._world_frames])
        return self._function("fk", ("q", "rho"), [("T_frames", frames),
                                                   ("T_ee", homogeneous(*self._ee))])

    @cached_property
    def jacobian(self) -> ca.Function:
        return self._function("jacobian", ("q", "rho"), [("J", self.jacobian_expr)])

    @cached_property
    def jdot_qd_expr(self) -> ca.SX:
        """Jd qd: the end effector's acceleration [a; wd] at qdd = 0, by a forward recursion over
        the world frames (joint i's frame origin is fixed on link i-1 for a revolute joint and
        slides along z_i for a prismatic one). A third fewer SX instructions than
        differentiating J qd (6R: 518 against 781), and so a smaller loop-2 Hessian."""
        qd = self.sym.qd
        w, wd, a = ca.SX.zeros(3), ca.SX.zeros(3), ca.SX.zeros(3)
        p_prev = self._world_frames[0][1]
        for i, joint in enumerate(self.chain.joints):
            rot_i, p_i = self._world_frames[i + 1]
            r, zq = p_i - p_prev, rot_i[:, 2] * qd[i]
            a = a + ca.cross(wd, r) + ca.cross(w, ca.cross(w, r))
            if joint.type is JointType.R:
                wd, w = wd + ca.cross(w, zq), w + zq
            else:
                a = a + 2 * ca.cross(w, zq)
            p_prev = p_i
        r = self._ee[1] - p_prev
        return ca.vertcat(a + ca.cross(wd, r) + ca.cross(w, ca.cross(w, r)), wd)

    @cached_property
    def jdot_qd(self) -> ca.Function:
        return self._function("jdot_qd", ("q", "qd", "rho"), [("Jd_qd", self.jdot_qd_expr)])

    @cached_property
    def invdyn(self) -> ca.Function:
        return self._function("invdyn", ("q", "qd", "qdd", "rho", "g", "delta"),
                              [("tau", self.tau_expr)])

    @cached_property
    def regressor(self) -> ca.Function:
        return self._function("regressor", ("q", "qd", "qdd", "rho", "g"),
                              [("Phi", self.regressor_expr)])

    @cached_property
    def wrench(self) -> ca.Function:
        return self._function("wrench", ("q", "qd", "qdd", "rho", "g", "delta"),
                              [("w", self.wrench_expr)])

    @cached_property
    def wrench_regressor(self) -> ca.Function:
        return self._function("wrench_regressor", ("q", "qd", "qdd", "rho", "g"),
                              [("Phi_w", ca.jacobian(self.wrench_expr, self.sym.delta))])


def build_model(chain: Chain) -> ChainModel:
    return ChainModel(chain)
