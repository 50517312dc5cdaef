"""The bodies of a stored robot as drawable shapes, from `synth_cli.bodies.design_bodies` (the
one description of a stored design's bodies, also the URDF's).

A shape is a segment between a point in one frame and a point in another (frame indices 0..n
for the base and the link frames, n + 1 for the end-effector frame) with a radius:
- "line": the kinematic skeleton, O_i to O_{i+1} (to the tool point after O_n), thin;
- "tube" (a link capsule with the selected tube's outer radius, or the nominal one where the
  link has no tube) and "capsule" (tool, payload, drive capsules): synth's checked bodies,
  placed as synth places them (`RobotBodies`), drawn as capsules (a sphere when both ends
  coincide);
- "drive": a housing cylinder (motor, transmission) of the stored size on link j-1, centred
  at O_j at q_j = 0 along z_j (where `design/delta` puts it; a linear drive stays on its
  guide while the carriage moves);
- "marker": O_j of each joint when the results store no housing sizes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ORIGIN = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Shape:
    name: str
    kind: str                  # "line", "tube", "capsule", "drive" (a cylinder) or "marker"
    frame_a: int
    point_a: tuple[float, float, float]
    frame_b: int
    point_b: tuple[float, float, float]
    radius_m: float | None = None


def design_shapes(result, stored=None) -> tuple[Shape, ...]:
    """The shapes of a stored design (stored: the results file's settings, a `ResultsReader`
    or `StoredSettings`; see `design_bodies`)."""
    from ..bodies import design_bodies

    bodies = design_bodies(result, stored)
    n = bodies.robot.chain.n
    shapes = [Shape(f"axis{i}", "line", i, ORIGIN, i + 1, ORIGIN) for i in range(n + 1)]
    for body, r in zip(bodies.robot.bodies, bodies.radii):  # as synth places them
        shapes.append(Shape(body.name, "tube" if body.kind.value == "link" else "capsule",
                            body.frame_a, body.point_a, body.frame_b, body.point_b, float(r)))
    for b in bodies.bodies[len(bodies.robot.bodies):]:  # housings, on their links
        shapes.append(Shape(b.name, "drive", b.link, tuple(map(float, b.a)), b.link,
                            tuple(map(float, b.b)), b.radius_m))
    if not any(not b.checked for b in bodies.bodies):
        shapes += [Shape(f"joint{j}", "marker", j, ORIGIN, j, ORIGIN) for j in range(1, n + 1)]
    return tuple(shapes)


def endpoints(shapes, frames: np.ndarray, t_ee: np.ndarray):
    """World endpoints a, b (S, n_shapes, 3) from the world frames (S, n + 1, 4, 4) and the
    end-effector frames (S, 4, 4)."""
    allf = np.concatenate([np.asarray(frames, float), np.asarray(t_ee, float)[:, None]], axis=1)

    def place(fi, pts):
        f = allf[:, fi]
        return np.einsum("sbij,bj->sbi", f[..., :3, :3], pts) + f[..., :3, 3]

    return (place([s.frame_a for s in shapes], np.array([s.point_a for s in shapes])),
            place([s.frame_b for s in shapes], np.array([s.point_b for s in shapes])))
