"""Loop 3's radius rows (selection/clearance.py) against a hand computation."""

import numpy as np

from synth_cli.bodies import RadiusBudget
from synth_cli.selection.clearance import radius_limits


def test_radius_rows():
    budgets = (RadiusBudget("link1", "link3", 0.05), RadiusBudget("link0", "link2", 0.04),
               RadiusBudget("link3", None, 0.03), RadiusBudget("link0", None, 0.1),
               RadiusBudget("tool", "link1", 0.06))
    radii = {"link0": 0.02, "link1": 0.02, "link2": 0.02, "link3": 0.02, "tool": 0.01}
    lim = radius_limits(budgets, radii, tube_links=(0, 2))  # tubes on link1 and link3
    assert lim.names == ("clearance:link1/link3", "clearance:link3/environment",
                         "clearance:tool/link1")  # link0/link2 have no tube: not loop 3's
    big_r = np.array([[0.01, 0.03], [0.02, 0.03]])  # tube (link1, link3) x 2 designs
    g = lim.constraints(big_r)
    expected = np.array([[(0.01 + 0.02) / 0.05, 0.02 / 0.03, (0.01 + 0.01) / 0.06],
                         [(0.03 + 0.03) / 0.05, 0.03 / 0.03, (0.03 + 0.01) / 0.06]]) - 1
    np.testing.assert_allclose(g, expected)
    assert radius_limits(budgets[1:2], radii, (0, 2)) is None
