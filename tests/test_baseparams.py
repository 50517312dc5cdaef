"""Base parameters: the paper's Table 1 counts, Khalil's column choice, exact grouping."""

from __future__ import annotations

import numpy as np
import pytest

from chains import random_chain, random_delta, random_gravity, random_state
from synth_cli.robots import reference_chain, reference_delta
from synth_cli.symbolic import build_model, identify_base_parameters
from synth_cli.symbolic.baseparams import base_invdyn_function, base_regressor_function
from synth_cli.table import PAPER, table_row

# gravity general / along axis 1 (-z0): (dim beta, zeros) from reference-robots.md
COUNTS = {"scara": ((10, (19, 40)), (8, (13, 32))),
          "industrial": ((38, (87, 228)), (36, (77, 216))),
          "lwr": ((45, (124, 315)), (43, (114, 301)))}


@pytest.mark.parametrize("robot", list(COUNTS))
def test_counts_match_paper(robot):
    model = build_model(reference_chain(robot))
    (nb, zeros), (nb_z, zeros_z) = COUNTS[robot]
    general = identify_base_parameters(model)
    assert (general.n_beta, general.zeros) == (nb, zeros)
    assert general.n_beta == PAPER[robot]["n_beta"]
    along_axis = identify_base_parameters(model, gravity=[0, 0, -9.81])
    assert (along_axis.n_beta, along_axis.zeros) == (nb_z, zeros_z)


def test_khalil_choice_of_independent_parameters():
    scara = identify_base_parameters(build_model(reference_chain("scara")))
    assert scara.names == ("ZZ1", "MX1", "MY1", "ZZ2", "MX2", "MY2", "M3", "ZZ4", "MX4", "MY4")
    lwr = identify_base_parameters(build_model(reference_chain("lwr")))
    expected = ["ZZ1", "MX1", "MY1"] + [f"{p}{i}" for i in range(2, 8)
                                        for p in ("XX", "XY", "XZ", "YZ", "ZZ", "MX", "MY")]
    assert list(lwr.names) == expected


def test_plain_qr_pivoting_gives_other_zeros():
    """The column choice matters: QR with pivoting picks a basis with fewer zeros on the LWR."""
    scipy_linalg = pytest.importorskip("scipy.linalg")
    from synth_cli.symbolic.baseparams import _random_samples, stacked_regressor

    model = build_model(reference_chain("lwr"))
    rho = np.array(model.chain.rho_vector())
    phi = stacked_regressor(model, rho, *_random_samples(model, 40, None,
                                                         np.random.default_rng(0)))
    a = phi.reshape(-1, 70)
    _, r, piv = scipy_linalg.qr(a / np.linalg.norm(a, axis=0).clip(1e-300), pivoting=True,
                                mode="economic")
    rank = int((np.abs(np.diag(r)) > 1e-8 * abs(r[0, 0])).sum())
    assert rank == 45
    block = phi[:, :, np.sort(piv[:rank])]
    zeros = int(np.all(np.abs(block) < 1e-10 * np.abs(phi).max(), axis=0).sum())
    assert zeros != 124


@pytest.mark.parametrize("seed", range(10))
def test_grouping_is_exact_for_random_chains(seed):
    rng = np.random.default_rng(seed)
    chain, rho = random_chain(rng)
    model = build_model(chain)
    base = identify_base_parameters(model, rho)
    f_beta = base_regressor_function(model, base)
    f_dyn = base_invdyn_function(model, base)
    delta = random_delta(rng, chain.n)
    beta = base.beta(delta)
    for _ in range(5):
        q, qd, qdd = random_state(rng, chain.n)
        g = random_gravity(rng)
        tau = np.array(model.invdyn(q, qd, qdd, rho, g, delta)).ravel()
        scale = max(1.0, np.abs(tau).max())
        np.testing.assert_allclose(np.array(f_beta(q, qd, qdd, rho, g)) @ beta, tau,
                                   atol=1e-10 * scale)
        np.testing.assert_allclose(np.array(f_dyn(q, qd, qdd, rho, g, beta)).ravel(), tau,
                                   atol=1e-10 * scale)


def test_k_has_identity_on_independent_columns_and_batches():
    model = build_model(reference_chain("industrial"))
    base = identify_base_parameters(model)
    np.testing.assert_array_equal(base.K[:, list(base.independent)], np.eye(base.n_beta))
    deltas = np.stack([reference_delta("industrial") * s for s in (1.0, 2.0, 0.5)], axis=1)
    np.testing.assert_allclose(base.beta(deltas)[:, 1], 2 * base.beta(deltas[:, 0]))


def test_table_row_lwr():
    row = table_row("lwr")
    assert (row.dof, row.n_rho, row.n_delta, row.n_beta) == (7, 3, 70, 45)
    assert row.zeros == [124, 315]
    # the product uses exactly the structural non-zeros: one multiplication each, plus sums
    nnz = 315 - 124
    assert row.ops_product == nnz + (nnz - 7)
    assert 0 < row.decrease < 1
