"""The bodies of an exported robot as URDF primitives in their link frames.

Geometry from `synth_cli.bodies.design_bodies` (the one description of a stored design's
bodies): each body sits on the link that carries it (a link capsule that runs to a prismatic
joint's moving carriage is not rigid; it is written as it is at q = 0). URDF has no capsule,
so each capsule synth checks (links, tool, payload, drives) is a cylinder along its axis
segment plus a sphere at each end, of the capsule's radius (a capsule whose ends coincide,
such as the payload, is one sphere). The drive housings (motor and transmission of each
joint, unchecked) are solid cylinders. `to_urdf` writes every part as a `<visual>` and a
`<collision>` element named `<body>` (cylinder or lone sphere), `<body>_a` and `<body>_b`
(the end spheres).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bodies import design_bodies

COLOURS = {"link": (0.75, 0.76, 0.78, 1.0), "tool": (0.55, 0.56, 0.6, 1.0),
           "payload": (0.2, 0.6, 0.3, 1.0), "drive": (0.4, 0.4, 0.45, 1.0),
           "motor": (0.15, 0.25, 0.55, 1.0), "transmission": (0.85, 0.45, 0.1, 1.0)}
MIN_LENGTH_M = 1e-9  # a capsule shorter than this is written as one sphere


@dataclass(frozen=True, eq=False)
class Part:
    """One URDF primitive on `link` (0 = base): a cylinder (z along its axis, centred) or a
    sphere at the origin of `pose` (4 x 4 in the link frame)."""

    link: int
    name: str             # the element's name: the body's, with _a / _b for end spheres
    body: str             # the body's name
    kind: str             # the body's kind (colour)
    shape: str            # "cylinder" or "sphere"
    pose: np.ndarray
    radius_m: float
    length_m: float = 0.0


def axis_frame(centre, axis) -> np.ndarray:
    """4 x 4 pose with z along `axis` and the origin at `centre`."""
    z = np.asarray(axis, float) / np.linalg.norm(axis)
    helper = np.eye(3)[int(np.argmin(np.abs(z)))]
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    t = np.eye(4)
    t[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    t[:3, 3] = centre
    return t


def _at(p) -> np.ndarray:
    t = np.eye(4)
    t[:3, 3] = p
    return t


def body_parts(body) -> list[Part]:
    """The URDF primitives of one `DesignBody`."""
    length = body.length_m
    if length < MIN_LENGTH_M:
        return [Part(body.link, body.name, body.name, body.kind, "sphere", _at(body.a),
                     body.radius_m)]
    cyl = Part(body.link, body.name, body.name, body.kind, "cylinder",
               axis_frame((body.a + body.b) / 2, body.b - body.a), body.radius_m, length)
    if body.shape == "cylinder":
        return [cyl]
    return [cyl] + [Part(body.link, f"{body.name}_{end}", body.name, body.kind, "sphere",
                         _at(p), body.radius_m) for end, p in (("a", body.a), ("b", body.b))]


def robot_parts(result, stored=None) -> list[Part]:
    """Every body of a stored design as URDF primitives (stored: see `design_bodies`)."""
    return [p for body in design_bodies(result, stored).bodies for p in body_parts(body)]
