"""The three-segment torque-twist curve of a gear (Harmonic Drive's T1, T2, K1, K2, K3).

phi(T) = T / K1 for |T| <= T1, T1 / K1 + (|T| - T1) / K2 up to T2, and T1 / K1 + (T2 - T1) / K2
+ (|T| - T2) / K3 above, odd in T. A single rigidity K is the curve (0, 0, K, K, K). Every
argument broadcasts, so one call maps the torques of all joints, samples and designs.
"""

from __future__ import annotations

import numpy as np


def gear_twist(tau, t1, t2, k1, k2, k3):
    """Output twist (rad, or m for a linear drive) under the output torque (force) tau."""
    a = np.abs(tau)
    corr = np.maximum(a - t1, 0) * (1 / k1 - 1 / k2) + np.maximum(a - t2, 0) * (1 / k2 - 1 / k3)
    return tau / k1 - np.copysign(corr, tau)


def gear_tangent_stiffness(tau, t1, t2, k1, k2, k3):
    """d tau / d phi at tau: the slope of the segment |tau| lies on (K1 at |tau| = T1)."""
    a = np.abs(tau)
    return np.where(a <= t1, k1, np.where(a <= t2, k2, k3))


def curve_coefficients(t1, t2, k1, k2, k3):
    """(T1, T2, 1/K1 - 1/K2, 1/K2 - 1/K3, 1/K3): the form `twist_from` evaluates."""
    return t1, t2, 1 / k1 - 1 / k2, 1 / k2 - 1 / k3, 1 / k3


def twist_from(tau, coefficients):
    """`gear_twist` from `curve_coefficients` in nine array passes (the loop-3 fast path):
    phi = tau / K3 + (1/K1 - 1/K2) clip(tau, -T1, T1) + (1/K2 - 1/K3) clip(tau, -T2, T2)."""
    t1, t2, d1, d2, s3 = coefficients
    out = np.minimum(tau, t1)
    np.maximum(out, -t1, out=out)
    out *= d1
    tmp = np.minimum(tau, t2)
    np.maximum(tmp, -t2, out=tmp)
    tmp *= d2
    out += tmp
    np.multiply(tau, s3, out=tmp)
    out += tmp
    return out


def twist_bounds(coefficients, shape):
    """The `curve_coefficients` of (1, n, P) curves as full arrays of `shape` (k, n, P), with
    the negated limits: (T1, -T1, T2, -T2, 1/K1 - 1/K2, 1/K2 - 1/K3, 1/K3) for `twist_into`
    (a full operand is a third faster than a broadcast one in numpy's elementwise loops)."""
    t1, t2, d1, d2, s3 = coefficients
    return [np.ascontiguousarray(np.broadcast_to(x, shape))
            for x in (t1, np.negative(t1), t2, np.negative(t2), d1, d2, s3)]


def twist_into(tau, bounds, out, tmp):
    """`twist_from` into the buffers out and tmp (same shape as tau), the same operations in
    the same order (bit-identical); bounds from `twist_bounds`, their first tau.shape[0] rows
    used. Returns out."""
    k = tau.shape[0]
    t1, nt1, t2, nt2, d1, d2, s3 = (b[:k] for b in bounds)
    np.minimum(tau, t1, out=out)
    np.maximum(out, nt1, out=out)
    out *= d1
    np.minimum(tau, t2, out=tmp)
    np.maximum(tmp, nt2, out=tmp)
    tmp *= d2
    out += tmp
    np.multiply(tau, s3, out=tmp)
    out += tmp
    return out
