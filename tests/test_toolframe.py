"""The tool frame of 2T1R and 3T1R tasks: its z axis is the world z axis at any q for every
such structure, with the offset given in the tool frame; the world vertical in the last joint
frame does not depend on rho except for S4RPPP1 (where `realign` turns the tool frame at the
optimum)."""

from __future__ import annotations

import numpy as np
import pytest

from synth_cli.chain import Placement
from synth_cli.dof import TaskDoF
from synth_cli.kinematics.toolframe import realign, tool_placement
from synth_cli.structures import enumerate_structures
from synth_cli.symbolic import build_model


RHO_DEPENDENT = {"S4RPPP1"}


@pytest.mark.parametrize("dof", [TaskDoF.PLANAR, TaskDoF.SCHOENFLIES])
def test_tool_frame_z_is_the_world_z_for_every_structure(dof):
    rng = np.random.default_rng(5)
    for s in enumerate_structures(dof):
        base = Placement(yaw=rng.uniform(-3, 3))
        chain = s.chain(base=base)
        rho0 = rng.uniform(-0.5, 0.5, chain.n_rho)
        offset = np.array([0.1, -0.05, 0.02])
        ee0 = tool_placement(chain, rho0, dof, offset)
        bare = build_model(chain)
        for _ in range(4):
            q, rho = rng.uniform(-1.5, 1.5, chain.n), rng.uniform(-0.5, 0.5, chain.n_rho)
            ee = tool_placement(chain, rho, dof, offset)
            assert (realign(ee0, chain, rho, dof) == ee0) == (s.name not in RHO_DEPENDENT)
            _, t = build_model(s.chain(base=base, ee=ee)).fk(q, rho)
            _, t_n = bare.fk(q, rho)
            t, t_n = np.asarray(t.full()), np.asarray(t_n.full())
            np.testing.assert_allclose(t[:3, 2], [0, 0, 1], atol=1e-12, err_msg=s.name)
            # the offset is given in the tool frame
            np.testing.assert_allclose(t[:3, 3], t_n[:3, 3] + t[:3, :3] @ offset, atol=1e-12)


def test_3t3r_keeps_the_last_joint_frame():
    ee = tool_placement(None, None, TaskDoF.GENERAL, (0.0, 0.0, 0.1))
    assert ee == Placement(z=0.1) and realign(ee, None, None, TaskDoF.GENERAL) is ee


def test_alignment_memo_and_cached_chain_params_equal_a_fresh_computation():
    """`alignment` keeps one forward kinematics per bare chain and `Chain.params` is computed
    once per (frozen) chain: both give what a fresh build gives, also for chains that differ
    only in their end effector or base (free entries there are parameters too)."""
    import dataclasses

    from synth_cli.kinematics.toolframe import UP, alignment

    s = next(s for s in enumerate_structures(TaskDoF.SCHOENFLIES) if s.name in RHO_DEPENDENT)
    chain = s.chain(base=Placement(yaw=0.3))
    rho = np.linspace(-0.4, 0.4, chain.n_rho)
    for ee in (Placement(), Placement(x=0.1, yaw=0.7)):
        other = dataclasses.replace(chain, ee=ee)
        _, t = build_model(dataclasses.replace(other, ee=Placement())).fk(np.zeros(chain.n), rho)
        up = np.asarray(t.full())[:3, :3].T @ UP
        rot = alignment(other, rho)
        assert np.array_equal(rot[:, 2], up / np.linalg.norm(up))
        assert np.array_equal(alignment(other, rho), rot)
    free = dataclasses.replace(chain, base=Placement(x="base_x", yaw="base_yaw"),
                               ee=Placement(z="tool_z"))
    assert chain.params + ("base_x", "base_yaw", "tool_z") == free.params
    assert free.n_rho == chain.n_rho + 3 and chain.params == s.chain().params
