"""Recursive Newton-Euler over an MDH chain, written once.

Inertial parameters are taken about each link frame origin (Khalil's formulation), so the
recursion is linear in delta; the regressors are its exact Jacobians with respect to delta.
Gravity enters as the acceleration -g of the base frame.
"""

from __future__ import annotations

import casadi as ca

from ..chain import JointType

Z = ca.SX(ca.DM([0.0, 0.0, 1.0]))


def _inertia(d) -> ca.SX:
    xx, xy, xz, yy, yz, zz = (d[k] for k in range(6))
    return ca.vertcat(ca.horzcat(xx, xy, xz), ca.horzcat(xy, yy, yz), ca.horzcat(xz, yz, zz))


def newton_euler(types, transforms, qd, qdd, g0, delta):
    """Joint torques and joint wrenches of a serial chain.

    types: JointType per joint; transforms: (R_{i-1,i}, p_{i-1,i}) per joint; g0: gravity in
    frame 0; delta: 10 n inertial parameters. Returns (tau (n), [(f_i, m_i) in frame i]):
    f_i, m_i is the wrench link i-1 exerts on link i through joint i, about O_i.
    """
    n = len(types)
    w = ca.SX.zeros(3)
    wd = ca.SX.zeros(3)
    vd = -g0
    forces, moments = [], []
    for i in range(n):
        rot, p = transforms[i]
        rt = rot.T
        prismatic = types[i] is JointType.P
        vd = rt @ (vd + ca.cross(wd, p) + ca.cross(w, ca.cross(w, p)))
        w_in = rt @ w
        if prismatic:
            vd = vd + qdd[i] * Z + 2 * ca.cross(w_in, qd[i] * Z)
            w, wd = w_in, rt @ wd
        else:
            w = w_in + qd[i] * Z
            wd = rt @ wd + qdd[i] * Z + ca.cross(w_in, qd[i] * Z)
        d = delta[10 * i:10 * i + 10]
        inertia, ms, m = _inertia(d), d[6:9], d[9]
        forces.append(m * vd + ca.cross(wd, ms) + ca.cross(w, ca.cross(w, ms)))
        moments.append(inertia @ wd + ca.cross(w, inertia @ w) + ca.cross(ms, vd))
    f_next = ca.SX.zeros(3)
    m_next = ca.SX.zeros(3)
    wrenches = [None] * n
    tau = [None] * n
    for i in reversed(range(n)):
        if i + 1 < n:
            rot, p = transforms[i + 1]
            f_out = rot @ f_next
            m_out = rot @ m_next + ca.cross(p, f_out)
        else:
            f_out, m_out = ca.SX.zeros(3), ca.SX.zeros(3)
        f_i = forces[i] + f_out
        m_i = moments[i] + m_out
        wrenches[i] = (f_i, m_i)
        tau[i] = f_i[2] if types[i] is JointType.P else m_i[2]
        f_next, m_next = f_i, m_i
    return ca.vertcat(*tau), wrenches
