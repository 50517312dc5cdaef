"""Where things sit: joint origins, joint axes and link-tube segments of a chain at rho.

Frame positions come from the forward kinematics at q = 0: the origin of frame j and its z axis
expressed in frame j-1 do not depend on q_j or q_{j-1} in modified DH (for a prismatic joint j
they are taken at q_j = 0). The tube of link i runs straight from O_i to O_{i+1} (to the
end-effector origin for the last link).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..regressors.stack import canonical_model


@dataclass(frozen=True, eq=False)
class LinkGeometry:
    """joint_pos[j], joint_axis[j]: origin and z axis of frame j+1 in frame j (j = 0..n-1,
    frame 0 is the base); tube_end[i]: far end of the tube of link i+1 in frame i+1;
    ee_rot, ee_pos: end-effector frame in frame n."""

    joint_pos: np.ndarray
    joint_axis: np.ndarray
    tube_end: np.ndarray
    ee_rot: np.ndarray
    ee_pos: np.ndarray

    def tube_length(self, i: int) -> float:
        return float(np.linalg.norm(self.tube_end[i]))


def link_geometry(chain, rho) -> LinkGeometry:
    model, shift = canonical_model(chain)  # the same bits as chain's own model at q = 0
    n = chain.n
    frames, t_ee = model.fk(np.zeros(n) + shift, np.asarray(rho, dtype=float))
    frames = np.asarray(frames.full()).reshape(4, n + 1, 4).transpose(1, 0, 2)
    t_ee = np.asarray(t_ee.full())
    inv = [np.linalg.inv(f) for f in frames]
    rel = [inv[j] @ frames[j + 1] for j in range(n)]
    ee = inv[n] @ t_ee
    tube_end = np.array([rel[i + 1][:3, 3] for i in range(n - 1)] + [ee[:3, 3]])
    return LinkGeometry(joint_pos=np.array([r[:3, 3] for r in rel]),
                        joint_axis=np.array([r[:3, 2] for r in rel]),
                        tube_end=tube_end, ee_rot=ee[:3, :3], ee_pos=ee[:3, 3])


def skew(v) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _six(m: np.ndarray) -> np.ndarray:
    return np.array([m[0, 0], m[0, 1], m[0, 2], m[1, 1], m[1, 2], m[2, 2]])


def point_mass_column(p) -> np.ndarray:
    """delta (10) of a unit point mass at p."""
    p = np.asarray(p, dtype=float)
    s = skew(p)
    return np.concatenate([_six(s.T @ s), p, [1.0]])


def housing_columns(axis) -> tuple[np.ndarray, np.ndarray]:
    """delta of an inertia s_perp (I - u u^T) + s_ax u u^T about the frame origin (a cylinder
    with axis u centred there, without its mass) is s_perp a + s_ax b: returns (a, b)."""
    u = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    uu = np.outer(u, u)
    return (np.concatenate([_six(np.eye(3) - uu), np.zeros(4)]),
            np.concatenate([_six(uu), np.zeros(4)]))


def tube_columns(end) -> tuple[np.ndarray, np.ndarray]:
    """delta of a thin-walled-or-not tube from the origin to `end` is m a + s b, with the mass m
    and s = m (R^2 + r^2) (outer and inner radius): returns (a, b)."""
    end = np.asarray(end, dtype=float)
    length = np.linalg.norm(end)
    u = end / length
    perp = np.eye(3) - np.outer(u, u)
    c = end / 2
    sc = skew(c)
    a = np.concatenate([_six(length**2 / 12 * perp + sc.T @ sc), c, [1.0]])
    b = np.concatenate([_six(0.25 * perp + 0.5 * np.outer(u, u)), np.zeros(4)])
    return a, b


def tube_frame(end) -> np.ndarray:
    """Rotation whose rows are (u, e1, e2): the tube axis and two perpendicular directions."""
    u = np.asarray(end, dtype=float) / np.linalg.norm(end)
    helper = np.eye(3)[np.argmin(np.abs(u))]
    e1 = np.cross(u, helper)
    e1 /= np.linalg.norm(e1)
    return np.vstack([u, e1, np.cross(u, e1)])
