"""Pinocchio's RNEA looped over the samples: the external reference a user would pick instead.

The model comes from `synth_cli.pinocchio_model` (the same MDH chain, base placement folded
into the first joint, gravity in the world frame); per delta only the link inertias change.
"""

from __future__ import annotations

import numpy as np

from ..pinocchio_model import pinocchio_model
from ..symbolic import delta_to_barycentric


def available() -> bool:
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return False
    return True


class PinocchioChain:
    """pin.Model of `chain` at kinematic parameters `rho` (in `chain.params` order)."""

    def __init__(self, chain, rho, gravity_mps2, delta0):
        import pinocchio as pin

        self._pin = pin
        self.model, _ = pinocchio_model(chain, np.asarray(rho, dtype=float), delta0,
                                        gravity=tuple(np.asarray(gravity_mps2, dtype=float)))
        self.joint_ids = [self.model.getJointId(f"joint{i + 1}") for i in range(chain.n)]
        self.data = self.model.createData()
        self.n = chain.n

    def set_delta(self, delta) -> None:
        pin, inertias = self._pin, self.model.inertias
        for i, jid in enumerate(self.joint_ids):
            mass, com, inertia = delta_to_barycentric(delta[10 * i:10 * i + 10])
            inertias[jid] = pin.Inertia(mass, com, inertia)

    def rnea_loop(self, qs, qds, qdds, out: np.ndarray) -> None:
        """out[s] = RNEA at sample s; qs, qds, qdds are sequences of (n,) rows."""
        rnea, model, data = self._pin.rnea, self.model, self.data
        for s in range(len(qs)):
            out[s] = rnea(model, data, qs[s], qds[s], qdds[s])
