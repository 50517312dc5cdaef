import numpy as np
import pytest

from synth_cli.symbolic.inertia import barycentric_to_delta, delta_names, delta_to_barycentric


def test_huygens_steiner_point_mass():
    """A point mass m at c: I_O = m (|c|^2 E - c c^T)."""
    c = np.array([0.3, -0.2, 0.5])
    d = barycentric_to_delta(2.0, c, np.zeros((3, 3)))
    io = 2.0 * (c @ c * np.eye(3) - np.outer(c, c))
    np.testing.assert_allclose(d[:6], [io[0, 0], io[0, 1], io[0, 2], io[1, 1], io[1, 2], io[2, 2]])
    np.testing.assert_allclose(d[6:], [0.6, -0.4, 1.0, 2.0])


def test_round_trip():
    rng = np.random.default_rng(0)
    a = rng.normal(size=(3, 3))
    ic = a @ a.T
    m, c, back = delta_to_barycentric(barycentric_to_delta(1.5, [0.1, 0.2, 0.3], ic))
    assert m == pytest.approx(1.5)
    np.testing.assert_allclose(c, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(back, ic, atol=1e-14)


def test_names_and_bad_mass():
    assert delta_names(2)[:3] == ["XX1", "XY1", "XZ1"] and delta_names(2)[-1] == "M2"
    with pytest.raises(ValueError):
        delta_to_barycentric(np.zeros(10))
