"""The bodies of a stored design, in the link frames that carry them: one answer for the URDF
export, the animation and the plots.

`design_bodies(result, stored)` returns every body of a stored design (a `StructureResult`):
- the bodies synth checked (`RobotBodies` of the optimized chain with the task's `bodies:`
  settings; `checked=True`, shape "capsule", a sphere when a == b): link capsules with the
  selected tube's outer radius (the nominal radius where a link has no tube), the tool
  capsule, the payload sphere and, when the task checks drives, the drive capsules; radii and
  lengths as the results store them (`bodies` attribute), so their clearances are the stored
  `clearance/min`;
- the drive housings of the selected parts (`checked=False`, shape "cylinder"): per joint j
  the motor and the transmission (`design/drives`), solid cylinders coaxial with z_j, centred
  at O_j at q_j = 0, on link j-1 (joint 1's on the base): where `design/delta` puts them.

Each body sits on one link (`link`: 0 = base, i = link i, the URDF's `base_link`/`link<i>`:
the lowest frame its ends are given in; a drive capsule on the frame of its joint) with its
axis endpoints a, b in that link's frame (MDH frame i) at q = 0. Every body is rigid on that
link except a link capsule that runs to the origin of a prismatic joint's frame (`rigid`
False: it changes length with q; a, b are its ends at q = 0, the segment of loop 3's tube). `DesignBodies.world(q)` places every body at any q (the checked ones exactly as loop 2
and the checks do); `clearances(q)` gives synth's exact clearances of the design. Checked
bodies come first, in `robot.bodies` order.

`stored` gives what the results file's root holds (`stored_settings(reader)`): the task's
`bodies:` settings, the payload's centre of mass and the environment. A `ResultsReader` may be
passed directly. Without it the settings are rebuilt from the stored body list (payload at
the end-effector origin, no environment).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace

import numpy as np

from ..chain import JointType
from .robot import BodyKind, Clearances, RobotBodies, frames_at, place_points
from .shapes import (BodySettings, Environment, InstallationSpace, Obstacle, ShapeKind,
                     SpaceKind)


@dataclass(frozen=True)
class StoredSettings:
    """The results file's root: the task's bodies settings, payload centre of mass (in the
    end-effector frame) and environment."""

    settings: BodySettings
    payload_com_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    environment: Environment = field(default_factory=Environment)


@dataclass(frozen=True, eq=False)
class DesignBody:
    """A capsule (a sphere when a == b) or a cylinder with axis a-b (3,) in the frame of
    `link`. kind: link, tool, payload, drive (checked capsules) or motor, transmission
    (housings)."""

    name: str
    kind: str
    link: int
    a: np.ndarray
    b: np.ndarray
    radius_m: float
    shape: str
    checked: bool
    rigid: bool = True  # False: synth's capsule changes with q (see `carried_bodies`)

    @property
    def length_m(self) -> float:
        return float(np.linalg.norm(self.b - self.a))


@dataclass(frozen=True, eq=False)
class DesignBodies:
    """The bodies of one stored design. robot/radii: synth's checked bodies and their radii
    (in `robot.bodies` order) for exact clearances."""

    bodies: tuple[DesignBody, ...]
    robot: RobotBodies
    radii: np.ndarray
    rho: np.ndarray
    environment: Environment

    @property
    def checked(self) -> tuple[DesignBody, ...]:
        return tuple(b for b in self.bodies if b.checked)

    def link_frames(self, q) -> np.ndarray:
        """World frames of the base and the links (S, n + 1, 4, 4) at joint positions q."""
        return frames_at(_model(self.robot.chain), q, self.rho)[0]

    def world(self, q) -> tuple[np.ndarray, np.ndarray]:
        """World endpoints a, b (S, len(bodies), 3) of every body at q (S, n): the checked
        bodies as synth places them (`RobotBodies.endpoints`), the housings on their links."""
        q = np.atleast_2d(np.asarray(q, float))
        frames, t_ee = frames_at(_model(self.robot.chain), q, self.rho)
        ca, cb = self.robot.endpoints(frames, t_ee)
        rest = [b for b in self.bodies if not b.checked]
        f = frames[:, [b.link for b in rest]]
        ha = np.array([b.a for b in rest]).reshape(-1, 3)
        hb = np.array([b.b for b in rest]).reshape(-1, 3)
        rot, p = f[..., :3, :3], f[..., :3, 3]
        return (np.concatenate([ca, np.einsum("sbij,bj->sbi", rot, ha) + p], axis=1),
                np.concatenate([cb, np.einsum("sbij,bj->sbi", rot, hb) + p], axis=1))

    def clearances(self, q, environment: Environment | None = None) -> Clearances:
        """Exact clearances of every checked pair at q (S, n) with the design's radii (the
        stored environment unless one is given)."""
        frames, t_ee = frames_at(_model(self.robot.chain), q, self.rho)
        a, b = self.robot.endpoints(frames, t_ee)
        env = self.environment if environment is None else environment
        return self.robot.clearances(a, b, env, self.radii)


def _model(chain):
    from ..symbolic import build_model
    return build_model(chain)


def stored_settings(reader) -> StoredSettings:
    """The bodies settings, payload centre of mass and environment of a results file (a
    `ResultsReader`); defaults where the file predates them."""
    raw = json.loads(reader.attrs.get("environment", "") or "{}")
    settings = BodySettings(**raw.get("bodies", {}))
    env = raw.get("environment")
    task = json.loads(reader.task_text or "{}")
    com = tuple(float(c) for c in task.get("payload", {}).get("com_m", (0.0, 0.0, 0.0)))
    return StoredSettings(settings, com, _environment(env) if env else Environment())


def _environment(d: dict) -> Environment:
    obstacles = tuple(Obstacle(o["name"], ShapeKind(o["kind"]), tuple(o["size_m"]),
                               tuple(o["position_m"]), tuple(o["rpy_rad"]))
                      for o in d.get("obstacles", ()))
    sp = d.get("space")
    space = None if sp is None else InstallationSpace(
        SpaceKind(sp["kind"]), tuple(sp["position_m"]), tuple(sp["size_m"]), sp["yaw_rad"],
        sp["radius_m"], tuple(sp["z_range_m"]))
    return Environment(obstacles, d.get("floor_z_m"), space, d.get("safety_distance_m", 0.01))


def _from_listing(result) -> BodySettings:
    """Settings that make the stored body list (radii come from the list itself)."""
    kinds = {b["kind"]: b for b in result.bodies}
    drive = kinds.get("drive")
    return BodySettings(link_radius_m=1.0 if "link" in kinds else 0.0,
                        tool_radius_m=kinds["tool"]["radius_m"] if "tool" in kinds else 0.0,
                        payload_radius_m=kinds["payload"]["radius_m"] if "payload" in kinds
                        else 0.0,
                        drive_radius_m=drive["radius_m"] if drive else 0.0,
                        drive_length_m=drive["length_m"] if drive else 0.0,
                        self_collision=bool(result.clearance_pairs))


def design_bodies(result, stored=None) -> DesignBodies:
    """Every body of a stored design (status ok or any result with kinematics) in the frames
    of the links that carry them; see the module docstring."""
    from ..results.robot import chain_of

    if result.rho is None or result.base is None:
        raise ValueError(f"structure {result.name} has no stored design")
    if stored is not None and not isinstance(stored, StoredSettings):
        stored = stored_settings(stored)
    chain, rho = chain_of(result)
    n = chain.n
    if stored is None:
        stored = StoredSettings(_from_listing(result) if result.bodies else BodySettings())
    settings = stored.settings
    listing = {b["name"]: b for b in result.bodies}
    if listing and settings.drive_radius_m > 0:  # drive capsules as stored
        d = next((b for b in result.bodies if b["kind"] == "drive"), None)
        if d is not None:
            settings = replace(settings, drive_length_m=d["length_m"], sizes_m=tuple(
                (b["name"], b["radius_m"], b["length_m"]) for b in result.bodies
                if b["kind"] == "drive"))  # each drive's own housing (pipeline/bodies.py)
    robot = RobotBodies(chain, settings, stored.payload_com_m)
    radii = robot.radii.copy()
    tubes = (result.tubes or {}).get("outer_diameter_m")
    front = getattr(result, "pareto", None)
    if tubes is None and front is not None and len(front):  # row 0 is the stored design
        tubes = front.tube_outer_diameter_m[0]
    for k, body in enumerate(robot.bodies):
        if body.name in listing:
            radii[k] = listing[body.name]["radius_m"]
        elif body.kind is BodyKind.LINK and tubes is not None and 1 <= body.links[0] <= n \
                and np.isfinite(tubes[body.links[0] - 1]):
            radii[k] = float(tubes[body.links[0] - 1]) / 2
    carried = carried_bodies(robot, rho, radii)
    frames, t_ee = frames_at(_model(chain), np.zeros((1, n)), rho)
    allf = np.concatenate([frames, t_ee[:, None]], axis=1)[0]
    return DesignBodies(carried + tuple(_housings(result, chain, allf)), robot, radii, rho,
                        stored.environment)


def carried_bodies(robot: RobotBodies, rho, radii=None) -> tuple[DesignBody, ...]:
    """synth's checked bodies of `robot` at rho, each in the frame of the link that carries
    it, with these radii (default: `robot.radii`), at q = 0. A body is rigid on that link
    unless it is a link capsule whose far end is the origin of a prismatic joint's frame: it
    runs to the moving carriage, changes length with q and is given at q = 0 (the segment of
    loop 3's tube of that link)."""
    n = robot.chain.n
    radii = robot.radii if radii is None else np.asarray(radii, float)
    frames, t_ee = frames_at(_model(robot.chain), np.zeros((1, n)), rho)
    allf = np.concatenate([frames, t_ee[:, None]], axis=1)[0]
    out = []
    for k, body in enumerate(robot.bodies):
        ends = ((body.frame_a, body.point_a), (body.frame_b, body.point_b))
        link = min(min(f, n) for f, _ in ends)
        inv = np.linalg.inv(allf[link])
        local = [inv[:3, :3] @ w + inv[:3, 3] for w in place_points(body, allf)]
        rigid = all(_rigid_on(robot.chain, f, p, link) for f, p in ends)
        out.append(DesignBody(body.name, body.kind.value, link, local[0], local[1],
                              float(radii[k]), "capsule", True, rigid))
    return tuple(out)


def _rigid_on(chain, frame: int, point, link: int) -> bool:
    """Whether `point` of `frame` is fixed in the frame of `link` for every q: the same
    frame, the end-effector frame on link n, or a point on the axis of a revolute joint
    `frame` = link + 1."""
    n = chain.n
    if frame == link or (frame == n + 1 and link == n):
        return True
    return (frame == link + 1 and chain.joints[frame - 1].type is JointType.R
            and point[0] == 0.0 and point[1] == 0.0)


def _housings(result, chain, allf) -> list[DesignBody]:
    """Motor and transmission of each joint j: on link j-1, centred at O_j (q = 0), along
    z_j (the inertia model's placement, `selection.space`)."""
    d = result.drives or {}
    if not all(f"{p}_{k}_m" in d for p in ("motor", "transmission")
               for k in ("diameter", "length")):
        return []
    out = []
    for j in range(1, chain.n + 1):
        rel = np.linalg.inv(allf[j - 1]) @ allf[j]
        for part in ("motor", "transmission"):
            dia, length = float(d[f"{part}_diameter_m"][j - 1]), float(d[f"{part}_length_m"][j - 1])
            if not (np.isfinite(dia) and np.isfinite(length) and dia > 0 and length > 0):
                continue
            half = rel[:3, 2] * length / 2
            out.append(DesignBody(f"drive{j}_{part}", part, j - 1, rel[:3, 3] - half,
                                  rel[:3, 3] + half, dia / 2, "cylinder", False))
    return out
