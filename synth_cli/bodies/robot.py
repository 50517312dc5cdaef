"""The bodies of a serial robot, defined once from its chain, and their clearances.

Bodies (every one a capsule for the distance computations; see `distance`):
- link i (i = 0..n): from the origin O_i of frame i to O_{i+1} (to the tool point, the
  end-effector origin, for i = n): the segment loop 3's tube of link i uses. Link 0 is the
  base's offset O_0..O_1. A link whose segment is structurally zero (joint i+1 revolute with
  b = a = d = 0; the tool point at O_n) has no body. When joint i+1 is prismatic, O_{i+1}
  slides along z_{i+1} relative to link i, so this capsule changes length with q_{i+1}: it is
  the one body that is not rigid on a link. The URDF export (`design`) writes it as it is at
  q_{i+1} = 0 (loop 3's tube segment); there only it equals the exported geometry. (A rigid
  alternative, ending where the axis z_{i+1} passes closest to O_i, was measured to change
  loop 2's outcomes, e.g. 4 of 10 planar structures at IPOPT's iteration cap: not adopted.)
- tool: a capsule on link n from O_n to the tool point with its own radius (optional).
- payload: a sphere at the payload's centre of mass (optional).
- drive j (j = 1..n): the housing cylinder of radius R and length L centred at O_j along the
  joint axis z_j; for distances it is the capsule with the same axis segment of length L and
  radius R, which contains the cylinder (conservative by at most R at the two ends).
Sizes are BodySettings' nominal ones (loop 2's first round) unless `BodySettings.sizes_m`
names the body (the selected tube's outer radius, the selected drive's housing).

Pairs checked for self-collision (the one place this rule lives): a body belongs to one link
(a drive to both links its joint connects: j-1 and j). Two links are neighbours when no link
body lies between them on the chain (so a zero-length link does not separate its
neighbours: the bodies around it meet at one point by construction). A pair is checked
unless the two bodies share a link or any of their links are neighbours; the base's bodies
(link 0) are checked like the others.

Environment: obstacles are checked against every body; the floor and the installation space
against every moving body (those not on link 0).
"""

from __future__ import annotations

import enum
import threading
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from ..chain import Chain, JointType
from . import distance
from .shapes import BodySettings, Environment, ShapeKind


class BodyKind(enum.Enum):
    LINK = "link"
    TOOL = "tool"
    PAYLOAD = "payload"
    DRIVE = "drive"


@dataclass(frozen=True)
class Body:
    """A capsule: endpoint k is `frame_k` (0..n; n + 1 = end-effector frame) applied to
    `point_k` (in that frame). links: the chain links it belongs to."""

    name: str
    kind: BodyKind
    links: tuple[int, ...]
    radius_m: float
    frame_a: int
    point_a: tuple[float, float, float]
    frame_b: int
    point_b: tuple[float, float, float]
    length_m: float = 0.0  # drive housing length (the cylinder); 0 for the others


def place_points(body: Body, allf) -> tuple[np.ndarray, np.ndarray]:
    """World endpoints of one body from the frames (n + 2, 4, 4) of one configuration (the
    base and link frames, then the end-effector frame)."""
    out = []
    for fi, pt in ((body.frame_a, body.point_a), (body.frame_b, body.point_b)):
        f = allf[fi]
        out.append(f[:3, :3] @ np.asarray(pt, float) + f[:3, 3])
    return out[0], out[1]


def _zero_offset(chain: Chain, i: int) -> bool:
    """True when link i's segment O_i..O_{i+1} is zero for every rho and q."""
    if i == chain.n:
        return all(isinstance(v, float) and v == 0.0
                   for v in (chain.ee.x, chain.ee.y, chain.ee.z))
    joint = chain.joints[i]
    return joint.type is JointType.R and all(
        isinstance(v, float) and v == 0.0 for v in (joint.b, joint.a, joint.d))


class RobotBodies:
    """The bodies of one chain and the pairs checked for self-collision."""

    def __init__(self, chain: Chain, settings: BodySettings,
                 payload_com_m=(0.0, 0.0, 0.0)):
        self.chain, self.settings, n = chain, settings, chain.n
        origin = (0.0, 0.0, 0.0)
        bodies = []
        radius = lambda name, nominal: settings.size_of(name, nominal)[0]  # noqa: E731
        for i in range(n + 1):
            if not _zero_offset(chain, i) and settings.link_radius_m > 0:
                bodies.append(Body(f"link{i}", BodyKind.LINK, (i,),
                                   radius(f"link{i}", settings.link_radius_m),
                                   i, origin, i + 1, origin))
        if settings.tool_radius_m > 0 and not _zero_offset(chain, n):
            bodies.append(Body("tool", BodyKind.TOOL, (n,),
                               radius("tool", settings.tool_radius_m),
                               n, origin, n + 1, origin))
        if settings.payload_radius_m > 0:
            com = tuple(float(c) for c in payload_com_m)
            bodies.append(Body("payload", BodyKind.PAYLOAD, (n,),
                               radius("payload", settings.payload_radius_m),
                               n + 1, com, n + 1, com))
        if settings.drive_radius_m > 0:
            for j in range(1, n + 1):
                r_j, l_j = settings.size_of(f"drive{j}", settings.drive_radius_m,
                                            settings.drive_length_m)
                bodies.append(Body(f"drive{j}", BodyKind.DRIVE, (j - 1, j), r_j,
                                   j, (0.0, 0.0, -l_j / 2), j, (0.0, 0.0, l_j / 2), l_j))
        self.bodies: tuple[Body, ...] = tuple(bodies)
        self.radii = np.array([b.radius_m for b in bodies])

    @property
    def names(self) -> list[str]:
        return [b.name for b in self.bodies]

    def _neighbours(self, l1: int, l2: int) -> bool:
        lo, hi = min(l1, l2), max(l1, l2)
        link_bodies = {b.links[0] for b in self.bodies if b.kind is BodyKind.LINK}
        return not any(lo < m < hi for m in link_bodies)

    @cached_property
    def self_pairs(self) -> tuple[tuple[int, int], ...]:
        """Index pairs (i < k) of `bodies` checked for self-collision."""
        if not self.settings.self_collision:
            return ()
        pairs = []
        for i, a in enumerate(self.bodies):
            for k in range(i + 1, len(self.bodies)):
                b = self.bodies[k]
                if any(la == lb or self._neighbours(la, lb) for la in a.links
                       for lb in b.links):
                    continue
                pairs.append((i, k))
        return tuple(pairs)

    @cached_property
    def moving(self) -> np.ndarray:
        """Indices of the bodies checked against the floor and the installation space."""
        return np.array([i for i, b in enumerate(self.bodies) if 0 not in b.links], dtype=int)

    # -- geometry ------------------------------------------------------------------------
    def endpoints(self, frames: np.ndarray, t_ee: np.ndarray):
        """World endpoints a, b (S, nb, 3) from the world frames (S, n + 1, 4, 4) and the
        end-effector frames (S, 4, 4)."""
        # the frames column by column (S, n + 2, column, row): `frames_at` returns views of
        # such arrays, so this is a plain copy, and a body's columns are contiguous
        cols = np.concatenate([np.asarray(frames, float).transpose(0, 1, 3, 2),
                               np.asarray(t_ee, float)[:, None].transpose(0, 1, 3, 2)],
                              axis=1)

        def place(fi, pts):
            # (nb, column, row, S): body b's column j on every sample is g[b, j, :3]; the
            # samples innermost (long loops; C order: the output's too)
            g = cols[:, fi].transpose(1, 2, 3, 0)
            # R p + t term by term: the values of einsum("sbij,bj->sbi", r, pts) + t bit for
            # bit (numpy adds the three products in order for this layout; tested), in a
            # fraction of its time (the active set's and the starts' checks call this often)
            x = np.multiply(g[:, 0, :3], pts[0], order="C")
            np.add(x, np.multiply(g[:, 1, :3], pts[1], order="C"), out=x)
            np.add(x, np.multiply(g[:, 2, :3], pts[2], order="C"), out=x)
            np.add(x, g[:, 3, :3], out=x)
            # (S, nb, 3) laid out body by body, as the sum of views above made it before:
            # each body's (S, 3) is contiguous for the distance functions
            return np.ascontiguousarray(x.transpose(0, 2, 1)).transpose(1, 0, 2)
        fa, fb, pa, pb = self._points
        return place(fa, pa), place(fb, pb)

    @cached_property
    def _points(self):
        """Per body: the frames of its two endpoints and the points in them (`endpoints`)."""
        pa = np.array([b.point_a for b in self.bodies]).reshape(-1, 3)
        pb = np.array([b.point_b for b in self.bodies]).reshape(-1, 3)
        # per coordinate j the (nb, 1, 1) column of the points' j-th coordinates
        return ([b.frame_a for b in self.bodies], [b.frame_b for b in self.bodies],
                [np.ascontiguousarray(pa[:, j, None, None]) for j in range(3)],
                [np.ascontiguousarray(pb[:, j, None, None]) for j in range(3)])

    def clearances(self, a: np.ndarray, b: np.ndarray, env: Environment | None,
                   radii: np.ndarray | None = None, below: float | None = None
                   ) -> "Clearances":
        """Clearance (surface distance; negative: penetration) of every checked pair at
        every sample: the self-collision pairs, every body against every obstacle, every
        moving body against the floor and the boundary of the installation space.
        `below` (m), for checks that only ask which clearances fall below it: a box or
        cylinder obstacle's clearance is then exact only where it is below `below`, and
        elsewhere a lower bound that is >= `below` (the distance of the segment's bounding
        box to a box, or of the segment to a cylinder's circumscribed sphere: the exact
        distance costs most of the checks' time)."""
        with np.errstate(all="ignore"):  # non-finite configurations give non-finite values
            return self._clearances(a, b, env, radii, below)

    def _clearances(self, a, b, env, radii, below=None) -> "Clearances":
        r = self.radii if radii is None else np.asarray(radii, float)
        labels = self.pair_labels(env)
        values = [self.pair_clearance(label, a, b, env, r, below) for label in labels]
        s = a.shape[0]
        return Clearances(tuple(labels), np.array(values).T.reshape(s, len(values)))

    @cached_property
    def _index(self) -> dict[str, int]:
        return {name: i for i, name in enumerate(self.names)}

    def pair_clearance(self, label: tuple[str, str], a, b, env: Environment | None,
                       radii: np.ndarray | None = None, below: float | None = None
                       ) -> np.ndarray:
        """The clearance of one checked pair (a `pair_labels` entry) on every sample of the
        endpoints a, b (S, nb, 3): its axis distance (`axis_distance`) less the radii of its
        bodies (default `radii`); `below` as in `clearances` (whose column of `label` this
        is; the sweep's exact values, bodies/sweep.py, are these too)."""
        r = self.radii if radii is None else radii
        i, k = self._index[label[0]], self._index.get(label[1])
        d = self.axis_distance(label[1], a[:, i], b[:, i], env, *(
            (a[:, k], b[:, k]) if k is not None else ()),
            exact_below=None if below is None else below + r[i])
        return d - r[i] - (r[k] if k is not None else 0.0)

    def pair_labels(self, env: Environment | None) -> list[tuple[str, str]]:
        """The checked pairs in `clearances` order: (body, other), other a body name,
        `obstacle <name>`, `floor` or `installation space`."""
        names = self.names
        labels = [(names[i], names[k]) for i, k in self.self_pairs]
        if env is not None:
            labels += [(body, f"obstacle {ob.name}") for ob in env.obstacles for body in names]
            for i in self.moving:
                if env.floor_z_m is not None:
                    labels.append((names[i], "floor"))
                if env.space is not None:
                    labels.append((names[i], "installation space"))
        return labels

    @staticmethod
    def axis_distance(other: str, a, b, env: Environment | None, a2=None, b2=None, *,
                      exact_below: float | None = None):
        """Distance of the axis segment a-b (..., 3) of a body to `other` (a `pair_labels`
        entry; a body: its axis segment a2-b2), radii not subtracted; for the installation
        space the distance to its boundary inside it. `exact_below`: for an obstacle, see
        `_obstacle`."""
        if a2 is not None:
            return distance.segment_segment(a, b, a2, b2)
        if other == "floor":
            return distance.segment_floor(a, b, env.floor_z_m)
        if other == "installation space":
            return np.minimum(env.space.clearance(a), env.space.clearance(b))
        name = other.removeprefix("obstacle ")
        return _obstacle(next(ob for ob in env.obstacles if ob.name == name), a, b, exact_below)


def _obstacle(ob, a, b, exact_below: float | None = None) -> np.ndarray:
    """Distance of segments a-b (S, 3) to an obstacle; with `exact_below`, for a box or a
    cylinder exact only where it is below that, elsewhere a lower bound >= exact_below (a
    segment lies in its bounding box and a cylinder in its circumscribed sphere)."""
    if ob.kind is ShapeKind.SPHERE:
        return distance.point_segment(ob.centre, a, b) - ob.size_m[0]
    if exact_below is not None:
        size = np.asarray(ob.size_m, float)
        if ob.kind is ShapeKind.BOX:  # the distance between the segment's bounding box
            # (in the box frame) and the box
            u, v = (a - ob.centre) @ ob.rotation, (b - ob.centre) @ ob.rotation
            half = size / 2
            gap = np.maximum(np.maximum(np.minimum(u, v) - half, -half - np.maximum(u, v)),
                             0.0)
            bound = np.sqrt(np.sum(gap * gap, axis=-1))
        else:  # the distance to the circumscribed sphere
            bound = distance.point_segment(ob.centre, a, b) - np.hypot(size[0], size[1] / 2)
        # a bound <= 0 says nothing about the depth inside; non-finite ones are exact too
        near = ~((bound >= exact_below) & (bound > 0))
        if not near.all():
            out = np.array(bound, dtype=float)
            if near.any():
                out[near] = _obstacle(ob, a[near], b[near])
            return out
    if ob.kind is ShapeKind.BOX:
        return distance.segment_box(a, b, ob.rotation, ob.centre, np.asarray(ob.size_m) / 2)
    return distance.segment_cylinder(a, b, ob.rotation, ob.centre, ob.size_m[0],
                                     ob.size_m[1] / 2)


@dataclass(frozen=True, eq=False)
class Clearances:
    """labels[k] = (body, other) of column k; values (S, K) in metres."""

    labels: tuple[tuple[str, str], ...]
    values: np.ndarray

    def __len__(self) -> int:
        return len(self.labels)

    def minimum(self) -> np.ndarray:
        """Per pair: the smallest clearance over the samples (K,)."""
        return self.values.min(axis=0) if len(self) else np.zeros(0)

    def worst(self) -> tuple[tuple[str, str], int, float] | None:
        """(pair, sample, clearance) of the smallest clearance, None without pairs."""
        if not len(self):
            return None
        s, k = np.unravel_index(np.argmin(self.values), self.values.shape)
        return self.labels[k], int(s), float(self.values[s, k])


_FK_MAPS: dict = {}
_FK_LOCK = threading.Lock()  # a buffer holds its argument pointers: one call at a time


def _fk_buffer(fk: ca.Function, s: int):
    """(buffer, trigger, output sizes) of fk with dense outputs mapped over s samples: its
    results are written straight into numpy arrays (a DM's conversion cost more than the
    evaluation), the same values as fk's."""
    sym = fk.sx_in() if fk.is_a("SXFunction") else fk.mx_in()
    dense = ca.Function(f"{fk.name()}_dense", sym, [ca.densify(o) for o in fk.call(sym)])
    buf, trigger = dense.map(s).buffer()
    return buf, trigger, [dense.numel_out(k) for k in range(dense.n_out())]


def frames_at(model, q: np.ndarray, rho) -> tuple[np.ndarray, np.ndarray]:
    """World frames (S, n + 1, 4, 4) and end-effector frames (S, 4, 4) at joint positions
    q (S, n) from a `ChainModel`; rho (n_rho,) for all or (S, n_rho), one per sample."""
    q = np.ascontiguousarray(np.atleast_2d(np.asarray(q, float)))
    s, n = q.shape
    rho = np.asarray(rho, float)
    rho = np.ascontiguousarray(np.broadcast_to(rho, (s, rho.shape[-1])))
    key = (id(model.fk), s)
    with _FK_LOCK:
        fk = _FK_MAPS.get(key)
        if fk is None or fk[0] is not model.fk:
            if len(_FK_MAPS) > 64:
                _FK_MAPS.clear()
            fk = _FK_MAPS[key] = (model.fk, *_fk_buffer(model.fk, s))
        _, buf, trigger, sizes = fk
        # column-major results: (columns, 4) row-major
        fr, ee = np.empty((sizes[0] * s // 4, 4)), np.empty((sizes[1] * s // 4, 4))
        buf.set_arg(0, memoryview(q))
        buf.set_arg(1, memoryview(rho))
        buf.set_res(0, memoryview(fr))
        buf.set_res(1, memoryview(ee))
        trigger()
    fr = fr.T.reshape(4, s, n + 1, 4).transpose(1, 2, 0, 3)
    ee = ee.T.reshape(4, s, 4).transpose(1, 0, 2)
    return fr, ee


__all__ = ["Body", "BodyKind", "Clearances", "RobotBodies", "frames_at", "place_points"]
