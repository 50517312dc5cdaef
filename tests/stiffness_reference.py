"""Independent reference for the accuracy model: the robot in Pinocchio with virtual springs.

Each gear is a torsional (or, for a prismatic joint, axial) spring on the joint itself, with the
torque-twist curve of the catalog; each link tube is cut into `segments` rigid pieces joined by
virtual 6-DoF springs (PX PY PZ RX RY RZ at the piece's tip, stiffness the inverse of the
piece's Euler-Bernoulli tip compliance). The static equilibrium under gravity and payload,
g(q) = spring forces, is solved by fixed-point iteration with Pinocchio's generalized gravity
at the deflected configuration (so it also holds the geometric effects synth leaves out).
"""

from __future__ import annotations

import numpy as np

from synth_cli.chain import JointType
from synth_cli.stiffness import gear_twist, tip_compliance
from synth_cli.symbolic.inertia import delta_to_barycentric


def _inertia(pin, delta_i, frame=np.eye(4)):
    """pin.Inertia of delta_i (link frame) expressed in `frame` (4x4 in the link frame)."""
    if delta_i[9] <= 1e-12:
        return pin.Inertia.Zero()
    m, c, ic = delta_to_barycentric(delta_i)
    rot, p = frame[:3, :3], frame[:3, 3]
    ic = rot.T @ ic @ rot
    w, v = np.linalg.eigh((ic + ic.T) / 2)          # point masses: I_C = 0 up to rounding
    ic = v @ np.diag(np.maximum(w, 1e-12)) @ v.T
    return pin.Inertia(m, rot.T @ (c - p), (ic + ic.T) / 2)


def deflected_tool(chain, rho, q, link_delta, tubes, curves, youngs, shear, gravity,
                   segments=12, iterations=200):
    """Tool-point displacement (3,) at configuration q.

    link_delta: per link the 10-vector of everything but its tube (link frame); tubes: dict
    link -> (rot rows (axis, e1, e2), length, mass, R, r); curves: per joint (t1, t2, k1, k2, k3).
    """
    import pinocchio as pin

    values = dict(zip(chain.params, np.ravel(rho)))
    model = pin.Model()
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    parent, springs, placement_fix = 0, [], np.eye(4)
    for i, joint in enumerate(chain.joints):
        t = joint.constant_transform(values)
        if i == 0:
            t = chain.base.matrix(values) @ t
        t = placement_fix @ t
        jm = pin.JointModelRZ() if joint.type is JointType.R else pin.JointModelPZ()
        parent = model.addJoint(parent, jm, pin.SE3(t[:3, :3], t[:3, 3]), f"joint{i + 1}")
        springs.append(("gear", model.joints[parent].idx_q, i))
        placement_fix = np.eye(4)
        if i in tubes:
            rot, length, mass, big_r, small_r = tubes[i]
            seg = length / segments
            m_s = mass / segments
            rr = big_r**2 + small_r**2
            seg_inertia = pin.Inertia(m_s, np.array([seg / 2, 0, 0]),
                                      np.diag([m_s * rr / 2, m_s * (3 * rr + seg**2) / 12,
                                               m_s * (3 * rr + seg**2) / 12]))
            ei = youngs * np.pi * (big_r**4 - small_r**4) / 4
            c_seg = tip_compliance(seg, youngs * np.pi * (big_r**2 - small_r**2), ei,
                                   2 * shear * np.pi * (big_r**4 - small_r**4) / 4)
            k_seg = np.linalg.inv(c_seg)
            frame = np.eye(4)
            frame[:3, :3] = rot.T                   # tube frame in the link frame
            model.appendBodyToJoint(parent, _place(pin, seg_inertia, frame), pin.SE3.Identity())
            for s in range(segments):
                start = pin.SE3(rot.T, rot.T @ np.array([seg, 0, 0])) if s == 0 else \
                    pin.SE3(np.eye(3), np.array([seg, 0, 0]))
                ids = []
                for k, jmodel in enumerate((pin.JointModelPX(), pin.JointModelPY(),
                                            pin.JointModelPZ(), pin.JointModelRX(),
                                            pin.JointModelRY(), pin.JointModelRZ())):
                    parent = model.addJoint(parent, jmodel, start if k == 0 else pin.SE3.Identity(),
                                            f"tube{i + 1}_{s}_{k}")
                    ids.append(model.joints[parent].idx_q)
                springs.append(("beam", ids, k_seg))
                if s < segments - 1:
                    model.appendBodyToJoint(parent, seg_inertia, pin.SE3.Identity())
            tip = np.eye(4)
            tip[:3, :3], tip[:3, 3] = rot.T, rot.T @ np.array([length, 0, 0])
            model.appendBodyToJoint(parent, _inertia(pin, link_delta[i], tip), pin.SE3.Identity())
            placement_fix = np.linalg.inv(tip)
        else:
            model.appendBodyToJoint(parent, _inertia(pin, link_delta[i]), pin.SE3.Identity())
    ee = placement_fix @ chain.ee.matrix(values)
    frame = model.addFrame(pin.Frame("ee", parent, pin.SE3(ee[:3, :3], ee[:3, 3]),
                                     pin.FrameType.OP_FRAME))
    data = model.createData()
    q0 = np.zeros(model.nq)
    for kind, idx, j in springs:
        if kind == "gear":
            q0[idx] = q[j]

    def tool(x):
        pin.framesForwardKinematics(model, data, x)
        return data.oMf[frame].translation.copy()

    x = q0.copy()
    for _ in range(iterations):
        g = pin.computeGeneralizedGravity(model, data, x)
        new = q0.copy()
        for kind, idx, extra in springs:
            if kind == "gear":
                new[idx] += -gear_twist(g[idx], *curves[extra])
            else:
                new[idx] = -np.linalg.solve(extra, g[idx])
        if np.max(np.abs(new - x)) < 1e-14:
            x = new
            break
        x = new
    return tool(x) - tool(q0)


def _place(pin, inertia, frame):
    """An inertia given in `frame` (4x4 in the parent joint frame) moved into the joint frame."""
    return pin.SE3(frame[:3, :3], frame[:3, 3]).act(inertia)


def reference_of(problem, chain, rho, x, q, gravity, segments=12):
    """`deflected_tool` for design x (genome) of a loop-3 DesignProblem (with accuracy) at q:
    its links split into the tube and everything else, its gear curves and tube sections."""
    sp = problem.space
    X = np.asarray(x)[None]
    tubes = sp.tube_properties(X)
    curves = problem.evaluate.accuracy.curves(X)
    c = np.append(sp.quantities(X), 1.0)
    delta = sp.delta0 + sp.A @ c[:-1]
    link_delta = [delta[10 * i:10 * i + 10].copy() for i in range(sp.n)]
    tube_info = {}
    mat = sp.catalogs.tubes.material(problem.settings.material)
    for m, i in enumerate(sp.tube_links):
        cols = list(sp.tube_quantity_columns(m))
        link_delta[i] -= sp.A[10 * i:10 * i + 10, cols] @ c[cols]
        tube_info[i] = (sp.tube_rot[m], sp.geometry.tube_length(i), tubes["mass"][m, 0],
                        tubes["R"][m, 0], tubes["r"][m, 0])
    return deflected_tool(chain, rho, q, link_delta, tube_info,
                          [tuple(cv[j, 0] for cv in curves) for j in range(sp.n)],
                          mat.youngs_modulus_pa, mat.shear_modulus_pa, gravity, segments)
