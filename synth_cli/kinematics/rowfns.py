"""The clearance rows and separating planes of a loop-2 problem's bodies and environment as
CasADi functions (the rows: kinematics/clearance.py, the planes: kinematics/separation.py);
a problem's one `RowFunctions` is its `Loop2Problem.rowfns`.

The clearance block: its own per-keypoint function of z = [rho, c, block] (only rho and q
enter), mapped over the keypoints; in the NLP (kinematics/nlp.py `Loop2Problem._build`) its
rows follow all other constraints of g, its Jacobian and Hessian parts are scattered like the
keypoint functions' (kinematics/sparse.py). A separating plane's functions take its variables
w after z; its rows follow the clearance rows. The active set (kinematics/activeset.py) reads
the rows' values, thresholds and labels here.
"""

from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from ..bodies import frames_at
from ..bodies.shapes import ShapeKind
from . import kernels as codegen
from . import separation as pl
from .clearance import (ACTIVATION_BAND_M, capsule_ends, clearance_rows, nlp_clearance_m,
                        self_rows)
from .kernels import kernels

if TYPE_CHECKING:
    from .nlp import Loop2Problem

# the kinds of active pairs that are separating planes (kinematics/separation.py), not rows:
# body-body ("self") and body-box obstacle ("box")
PLANES = frozenset({"self", "box"})
# the functions of the clearance rows and separating planes of the NLPs with rows compiled
# where `kernels.ROWS_BUILD` and the cache say so (`compiled_rows`); False: always CasADi's
# virtual machine (the same values bit for bit)
COMPILE_ROWS = True


class RowFunctions:
    """The clearance rows and separating planes of one `Loop2Problem` (its bodies,
    environment, chain and keypoints): their SX, per-keypoint functions (built once per set
    and kept), values and labels."""

    def __init__(self, problem: Loop2Problem):
        """Of `problem`'s chain model, bodies, environment and variable layout (copied, no
        reference back: the problem is freed when its last reference goes)."""
        self.model, self.bodies = problem.model, problem.bodies
        self.environment = problem.environment
        self.n, self.n_rho, self.nb = problem.n, problem.chain.n_rho, problem.nb
        self.m, self.nx = problem.m, problem.nx
        self.chain_key, self.exact_hessian = problem.chain_key, problem.exact_hessian

    @cached_property
    def sx(self):
        """(rc, block, g_c, thresholds): every clearance row of a keypoint (SX)."""
        n, nr = self.n, self.n_rho
        rc, blk = ca.SX.sym("rc", nr + n), ca.SX.sym("block", self.nb)
        frames, t_ee = self.model.fk(blk[:n], rc[:nr])
        labels: list = []
        g, thr = clearance_rows(self.bodies, self.environment, frames, t_ee,
                                ACTIVATION_BAND_M, labels)
        self._labels = tuple(labels)
        self._ends = capsule_ends(self.bodies, frames, t_ee)
        return rc, blk, g, thr

    @property
    def clearance_labels(self) -> tuple[tuple[str, str], ...]:
        """Per clearance row of a keypoint: its pair label (`RobotBodies.clearances`)."""
        self.sx  # noqa: B018
        return self._labels

    @property
    def ends(self) -> list[tuple]:
        """Per body its capsule's end points a, b at a keypoint, in `sx`'s rc and block
        (`clearance.capsule_ends`)."""
        self.sx  # noqa: B018
        return self._ends

    @cached_property
    def _fns(self) -> dict:
        return {}

    def clearance_functions(self, cols: tuple[int, ...] | None):
        """g_c (>= 0) of the rows `cols` of a keypoint (None: all), its Jacobian in z and the
        triangle of lam . g_c's Hessian (those two built on first use); None when there are
        no such rows."""
        if cols not in self._fns:
            rc, blk, g, thr = self.sx
            if cols is not None:
                g, thr = g[list(cols)], thr[list(cols)]
            self._fns[cols] = None if g.numel() == 0 else _ClearanceFunctions(rc, blk, g, thr)
        return self._fns[cols]

    @property
    def _every_row(self) -> dict[str, ca.Function] | None:
        """`clearance_functions` of every row."""
        return self.clearance_functions(None)

    @property
    def checks_clearance(self) -> bool:
        """Anything to check: self-collision pairs or a non-empty environment."""
        return bool(self.bodies.self_pairs) or (not self.environment.empty
                                                and len(self.bodies.bodies) > 0)

    def clearances(self, q: np.ndarray, rho: np.ndarray, below: float | None = None):
        """Exact `Clearances` of every checked pair at joint positions q (S, n) (the
        problem's joint coordinates); with `below`, exact where below it (for checks that
        only ask which fall below: `RobotBodies.clearances`)."""
        a, b = self.bodies.endpoints(*frames_at(self.model, q, rho))
        return self.bodies.clearances(a, b, self.environment, below=below)

    @cached_property
    def clearance_thresholds(self) -> np.ndarray:
        """(M nc,): per clearance row of g, its value at ACTIVATION_BAND_M more distance than
        the row requires (kinematics/clearance.py `clearance_rows`)."""
        loc = self._every_row
        return np.zeros(0) if loc is None else np.tile(loc["thresholds"], self.m)

    @cached_property
    def clearance_values(self) -> ca.Function:
        """x (nx) -> the clearance rows of g (M nc, keypoint-major like g), or None."""
        loc = self._every_row
        if loc is None:
            return None
        nrc = self.n_rho + self.n
        x = ca.MX.sym("x", self.nx)
        g = loc["g"].map(self.m, [True, False], [False])(
            x[:nrc], ca.reshape(x[nrc:], self.nb, self.m))
        return ca.Function("clearance_values", [x], [ca.vec(g)])

    @property
    def n_clearance(self) -> int:
        """Clearance constraints per keypoint."""
        loc = self._every_row
        return 0 if loc is None else loc["g"].numel_out(0)

    @cached_property
    def plane_units(self) -> list[tuple]:
        """The pairs that can be separating planes (`separation.plane_rows`): ("self", i, k)
        per self-collision pair with a row, ("box", i, obstacle) per body and box obstacle."""
        units = [("self", i, k) for i, k in self_rows(self.bodies, self.environment)]
        return units + [("box", i, ob) for ob in self.environment.obstacles
                        if ob.kind is ShapeKind.BOX for i in range(len(self.bodies.bodies))]

    @cached_property
    def plane_unit_of_row(self) -> np.ndarray:
        """Per clearance row of a keypoint: the index in `plane_units` of its pair when that
        pair's kind is in PLANES, else -1."""
        names = self.bodies.names
        label = {(names[u[1]], names[u[2]] if u[0] == "self" else f"obstacle {u[2].name}"): j
                 for j, u in enumerate(self.plane_units) if u[0] in PLANES}
        return np.array([label.get(lab, -1) for lab in self.clearance_labels], dtype=int)

    def plane_x0(self, x: np.ndarray, planes: tuple[int, ...]) -> np.ndarray:
        """The plane variables (M * 4 len(planes), keypoint-major) from the closest points of
        the pairs `planes` at x's keypoints."""
        if not planes:
            return np.zeros(0)
        nrc = self.n_rho + self.n
        pts = np.asarray(self._capsule_points(x[:nrc], np.reshape(
            x[nrc:self.nx], (self.m, self.nb)).T)).T.reshape(self.m, 2, -1, 3)
        units = [self.plane_units[j] for j in planes]
        return pl.plane_start(pts[:, 0], pts[:, 1], units, self.bodies.radii,
                              nlp_clearance_m(self.environment)).ravel()

    @cached_property
    def _capsule_points(self) -> ca.Function:
        """(rc, blocks (nb x M)) -> (6 nb x M): per keypoint every body's a, then every b."""
        rc, blk, _, _ = self.sx
        ends = self.ends
        f = ca.Function("capsule_points", [rc, blk], [ca.vertcat(
            *[a for a, _ in ends], *[b for _, b in ends])])
        return f.map(self.m, [True, False], [False])

    @cached_property
    def _plane_fns(self) -> dict:
        return {}

    def plane_functions(self, planes: tuple[int, ...]) -> dict:
        """g (the planes' rows of a keypoint), Jacobian and Hessian triangle in [z, w] of one
        keypoint (w: its plane variables), inputs (rc, block, w, r, [lam]) with r the
        radii r' of the rows ("radii": its value, `separation.plane_radii`): an input, so
        that the functions (and their compiled code) do not depend on the bodies' sizes, and
        the pipeline's rounds 2 and 3 reuse round 1's."""
        if planes not in self._plane_fns:
            rc, blk, _, _ = self.sx
            w = ca.SX.sym("w", pl.VARIABLES * len(planes))
            units = [self.plane_units[j] for j in planes]
            safety = nlp_clearance_m(self.environment)
            radii = pl.plane_radii(units, self.bodies.radii, safety)
            r = ca.SX.sym("r", radii.size)
            g = pl.plane_rows(self.ends, units, self.bodies.radii, safety, w, r)
            zw, lam = ca.vertcat(rc, blk, w), ca.SX.sym("lam", g.numel())
            self._plane_fns[planes] = {
                "g": ca.Function("kp_plane_g", [rc, blk, w, r], [g]),
                "jac": ca.Function("kp_plane_jac", [rc, blk, w, r], [g, ca.jacobian(g, zw)]),
                "hess": ca.Function("kp_plane_hess", [rc, blk, w, r, lam],
                                    [ca.triu(ca.hessian(ca.dot(lam, g), zw)[0])]),
                "radii": ca.DM(radii)}
        return self._plane_fns[planes]

    @cached_property
    def _compiled(self) -> dict:
        return {}

    def compiled_rows(self, cols: tuple[int, ...] | None, planes: tuple[int, ...] | None):
        """The functions of the clearance rows `cols` (`clearance_functions`; None when
        `planes` is given) or of the separating planes `planes` (`plane_functions`), with
        the Jacobian and the Hessian compiled where `SYNTH_LOOP2_CODEGEN` and
        `kernels.ROWS_BUILD` say so (kinematics/kernels.py: built in `compile` mode, loaded in
        every mode but `off`; the keypoint functions' cache and flags, the same values bit
        for bit); looked up once per set and problem. None when there are no such rows. g
        stays in the virtual machine: the NLP's g must have derivatives (nlpsol builds its
        gradient of the Lagrangian from it), a compiled function has none."""
        if not COMPILE_ROWS:
            return (self.plane_functions(planes) if planes is not None
                    else self.clearance_functions(cols))
        key = ("planes", planes) if planes is not None else ("rows", cols)
        if key not in self._compiled:
            loc = (self.plane_functions(planes) if planes is not None
                   else self.clearance_functions(cols))
            names = ("jac", "hess") if self.exact_hessian else ("jac",)
            if loc is not None:
                loc = kernels(self.chain_key, {k: loc[k] for k in ("g", *names)}, names=names,
                              build=codegen.ROWS_BUILD)
                if planes is not None:
                    loc["radii"] = self.plane_functions(planes)["radii"]
            self._compiled[key] = loc
        return self._compiled[key]


class _ClearanceFunctions(dict):
    """"thresholds" and "g" of a set of clearance rows of a keypoint; "jac" (g and its
    Jacobian in z = [rc, block]) and "hess" (the triangle of lam . g's Hessian) are built on
    first use: the problem's rows count and values (`n_clearance`, `clearance_values`, the
    active set's tests) need only g, and the NLP with every row, which needs the derivatives
    of all of them, is built only when a start needs it (kinematics/activeset.py)."""

    def __init__(self, rc, blk, g, thr):
        super().__init__(thresholds=thr, g=ca.Function("kp_clear_g", [rc, blk], [g]))
        self._sx = (rc, blk, g)

    def __missing__(self, key):
        rc, blk, g = self._sx
        z = ca.vertcat(rc, blk)
        if key == "jac":
            value = ca.Function("kp_clear_jac", [rc, blk], [g, ca.jacobian(g, z)])
        elif key == "hess":
            lam = ca.SX.sym("lam", g.numel())
            value = ca.Function("kp_clear_hess", [rc, blk, lam],
                                [ca.triu(ca.hessian(ca.dot(lam, g), z)[0])])
        else:
            raise KeyError(key)
        self[key] = value
        return value
