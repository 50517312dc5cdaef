"""The same chain as a Pinocchio model: the independent reference for tests and `synth bench`.

Pinocchio (`pip install pin`) is optional; it is imported only here, on use. Each MDH joint
becomes a placement RotZ(beta) TransZ(b) RotX(alpha) TransX(a) RotZ(theta) TransZ(d) (constant
parts, the joint offset included) followed by a revolute or prismatic joint about local z, so
Pinocchio's joint frame i is synth's frame i. The base placement goes into the first joint's
placement (the Pinocchio universe is the world frame) and gravity is given in the world frame.
"""

from __future__ import annotations

import numpy as np

from .chain import Chain, JointType
from .symbolic.inertia import delta_to_barycentric


def pinocchio_model(chain: Chain, rho, delta=None, gravity=(0.0, 0.0, -9.81)):
    """(model, ee_frame_id) for numeric rho (vector in `chain.params` order or mapping).

    delta (10 n) sets the link inertias (every link mass must be positive); without it the
    links get a unit-mass placeholder.
    """
    import pinocchio as pin

    values = rho if isinstance(rho, dict) else dict(zip(chain.params, np.ravel(rho)))
    model = pin.Model()
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    parent = 0
    for i, joint in enumerate(chain.joints):
        t = joint.constant_transform(values)
        if i == 0:
            t = chain.base.matrix(values) @ t
        placement = pin.SE3(t[:3, :3], t[:3, 3])
        jm = pin.JointModelRZ() if joint.type is JointType.R else pin.JointModelPZ()
        parent = model.addJoint(parent, jm, placement, f"joint{i + 1}")
        if delta is None:
            inertia = pin.Inertia(1.0, np.zeros(3), np.eye(3))
        else:
            m, c, ic = delta_to_barycentric(np.asarray(delta)[10 * i:10 * i + 10])
            inertia = pin.Inertia(m, c, ic)
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
    ee = chain.ee.matrix(values)
    frame = model.addFrame(pin.Frame("ee", parent, pin.SE3(ee[:3, :3], ee[:3, 3]),
                                     pin.FrameType.OP_FRAME))
    return model, frame
