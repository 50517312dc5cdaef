"""One model per structure for the candidates' geometry (`regressors.stack.canonical_model`):
loop 3's link geometry and the bodies' frames along a trajectory are the same bits as with
each candidate chain's own model (the offsets moved into q, as the regressor stacks do)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from synth_cli.bodies import frames_at
from synth_cli.chain import Placement
from synth_cli.dof import TaskDoF
from synth_cli.regressors.stack import canonical_model
from synth_cli.robots import reference_chain
from synth_cli.selection.geometry import link_geometry
from synth_cli.structures import enumerate_structures
from synth_cli.symbolic import build_model


def _chains(dof):
    if dof in ("industrial", "lwr"):  # 6 and 7 joints (enumerating 3T3R takes 20 s)
        yield reference_chain(dof)
        return
    structures = enumerate_structures(TaskDoF(dof))
    for s in structures[::max(1, len(structures) // 6)]:
        yield s.chain(base=Placement(x="bx", y="by", z=0.1, yaw="byaw"),
                      ee=Placement(x=0.1, yaw=-1.2))


def _candidates(dof, rng, per_structure=2):
    for chain in _chains(dof):
        for _ in range(per_structure):  # loop 2 moves each candidate's window into offsets
            joints = tuple(replace(j, offset=float(rng.uniform(-3.5, 3.5)))
                           if isinstance(j.offset, float) else j for j in chain.joints)
            yield replace(chain, joints=joints), rng.uniform(-0.6, 0.6, chain.n_rho)


def _own_geometry(chain, rho):
    """link_geometry as it was: the chain's own model at q = 0."""
    frames, t_ee = build_model(chain).fk(np.zeros(chain.n), rho)
    return np.asarray(frames.full()), np.asarray(t_ee.full())


@pytest.mark.parametrize("dof", ["2T1R", "3T1R", "industrial", "lwr"])
def test_geometry_and_frames_equal_the_chains_own_model_bit_for_bit(dof):
    rng = np.random.default_rng(11)
    for chain, rho in _candidates(dof, rng):
        model, shift = canonical_model(chain)
        frames, t_ee = model.fk(np.zeros(chain.n) + shift, rho)
        own_frames, own_ee = _own_geometry(chain, rho)
        assert np.asarray(frames.full()).tobytes() == own_frames.tobytes(), chain.name
        assert np.asarray(t_ee.full()).tobytes() == own_ee.tobytes(), chain.name
        geo = link_geometry(chain, rho)
        assert np.isfinite(geo.joint_pos).all() and geo.tube_end.shape == (chain.n, 3)
        q = rng.uniform(-3, 3, (7, chain.n))
        q[0] = 0.0
        ours = frames_at(model, q + shift, rho)
        own = frames_at(build_model(chain), q, rho)
        assert all(a.tobytes() == b.tobytes() for a, b in zip(ours, own)), chain.name
