"""The derivatives loop 2 gives IPOPT against CasADi's own (the NLP's f and g expanded to
SX, differentiated by nlpsol): one comparison shared by the NLP tests."""

from __future__ import annotations

import casadi as ca
import numpy as np

NAMES = ("nlp_grad_f", "nlp_jac_g", "nlp_hess_l")


def reference_solver(spec) -> ca.Function:
    """nlpsol of an NLP spec (`Loop2Problem._spec(s)`) with CasADi's own derivatives."""
    return ca.nlpsol("reference", "ipopt", spec, {"expand": True, "calc_lam_p": False})


def assert_same_derivatives(solver, reference, x, p, lam_g, names=NAMES) -> None:
    """grad_f, jac_g and the Lagrangian's Hessian (objective factor 0.7) of `solver` equal
    `reference`'s at (x, p, lam_g), as dense arrays of the same shape, to 1e-10."""
    for name in names:
        args = (x, p, 0.7, lam_g) if name == "nlp_hess_l" else (x, p)
        ours = solver.get_function(name)(*args)
        theirs = reference.get_function(name)(*args)
        ours = ours if isinstance(ours, tuple) else (ours,)
        theirs = theirs if isinstance(theirs, tuple) else (theirs,)
        for a, b in zip(ours, theirs):
            a, b = np.array(ca.DM(a).full()), np.array(ca.DM(b).full())
            assert a.shape == b.shape, name
            np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * np.abs(b).max())
