"""The end-effector trajectory of a task, sampled: t, pose, twist and its derivative (world frame).

Waypoints are joined by rest-to-rest segments: the position moves on the straight line, the
orientation about the fixed axis of the relative rotation (for 2T1R and 3T1R the yaw difference
itself, so turns beyond 180 degrees are possible), both with the same time law s(t) in [0, 1].
With R(s) = R_k exp(s theta [u]x): omega = R_k u theta s', omega' = R_k u theta s''.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..chain import rot_rpy
from ..dof import TaskDoF
from ..errors import ConfigError
from .schema import CsvSamples, Profile, Task, Waypoints

QUINTIC_PEAK_VELOCITY = 15.0 / 8.0  # max of s' for T = 1
QUINTIC_PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)  # max of |s''| for T = 1


@dataclass(frozen=True, eq=False)
class Trajectory:
    t_s: np.ndarray  # (N,)
    position_m: np.ndarray  # (N, 3)
    rotation: np.ndarray  # (N, 3, 3)
    velocity_m_s: np.ndarray  # (N, 3)
    angular_velocity_rad_s: np.ndarray  # (N, 3)
    acceleration_m_s2: np.ndarray  # (N, 3)
    angular_acceleration_rad_s2: np.ndarray  # (N, 3)

    @property
    def n(self) -> int:
        return len(self.t_s)

    @property
    def twist(self) -> np.ndarray:
        """(N, 6): [v, omega]."""
        return np.hstack([self.velocity_m_s, self.angular_velocity_rad_s])

    @property
    def twist_rate(self) -> np.ndarray:
        """(N, 6): [a, omega']."""
        return np.hstack([self.acceleration_m_s2, self.angular_acceleration_rad_s2])


def waypoint_pose(dof: TaskDoF, wp) -> tuple[np.ndarray, tuple[float, float, float]]:
    """Task coordinates -> (position, (roll, pitch, yaw))."""
    if dof is TaskDoF.PLANAR:
        return np.array([wp[0], wp[1], 0.0]), (0.0, 0.0, wp[2])
    if dof is TaskDoF.SCHOENFLIES:
        return np.array(wp[:3]), (0.0, 0.0, wp[3])
    return np.array(wp[:3]), tuple(wp[3:6])


def rotation_log(r: np.ndarray) -> tuple[np.ndarray, float]:
    """(unit axis, angle in [0, pi]) of a rotation matrix."""
    c = np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0)
    angle = math.acos(c)
    w = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if angle < 1e-12:
        return np.array([0.0, 0.0, 1.0]), 0.0
    if math.pi - angle < 1e-6:  # near pi: axis from the symmetric part
        b = (r + np.eye(3)) / 2.0
        axis = b[:, int(np.argmax(np.diag(b)))]
        return axis / np.linalg.norm(axis), angle
    return w / (2.0 * math.sin(angle)), angle


def rodrigues(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """exp(angle [axis]x) for many angles -> (N, 3, 3)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def _profile(profile: Profile, tau: np.ndarray, duration: float, blend: float):
    """s, s', s'' of the time law at normalized times tau in [0, 1]."""
    if profile is Profile.QUINTIC:
        s = tau**3 * (10 - 15 * tau + 6 * tau**2)
        sd = 30 * tau**2 * (1 - tau) ** 2 / duration
        sdd = 60 * tau * (1 - 3 * tau + 2 * tau**2) / duration**2
        return s, sd, sdd
    f = blend
    peak = 1.0 / (1.0 - f)
    acc = peak / f
    up, down = tau < f, tau > 1.0 - f
    s = np.where(up, acc * tau**2 / 2, np.where(down, 1 - acc * (1 - tau) ** 2 / 2,
                                                  acc * f**2 / 2 + peak * (tau - f)))
    sd = np.where(up, acc * tau, np.where(down, acc * (1 - tau), peak)) / duration
    sdd = np.where(up, acc, np.where(down, -acc, 0.0)) / duration**2
    return s, sd, sdd


def _segment_time(profile: Profile, length: float, v_max: float, a_max: float):
    """(minimum duration, blend time) of one rest-to-rest motion of the given length."""
    if length == 0.0:
        return 0.0, 0.0
    if profile is Profile.QUINTIC:
        return max(QUINTIC_PEAK_VELOCITY * length / v_max,
                   math.sqrt(QUINTIC_PEAK_ACCELERATION * length / a_max)), 0.0
    if length >= v_max**2 / a_max:
        return length / v_max + v_max / a_max, v_max / a_max
    t_half = math.sqrt(length / a_max)
    return 2 * t_half, t_half


def sample_waypoints(task: Task, spec: Waypoints) -> Trajectory:
    where = f"{task.source or task.name}: trajectory"
    poses = [waypoint_pose(task.dof, wp) for wp in spec.poses]
    rots = [rot_rpy(*rpy) for _, rpy in poses]
    segments = []  # (duration, blend fraction, dp, axis, angle)
    for k in range(len(poses) - 1):
        dp = poses[k + 1][0] - poses[k][0]
        if task.dof is TaskDoF.GENERAL:
            axis, angle = rotation_log(rots[k].T @ rots[k + 1])
        else:
            dyaw = poses[k + 1][1][2] - poses[k][1][2]
            axis, angle = np.array([0.0, 0.0, 1.0 if dyaw >= 0 else -1.0]), abs(dyaw)
        tp = _segment_time(spec.profile, float(np.linalg.norm(dp)), spec.max_velocity_m_s,
                           spec.max_acceleration_m_s2)
        tr = _segment_time(spec.profile, angle, spec.max_angular_velocity_rad_s,
                           spec.max_angular_acceleration_rad_s2)
        duration, blend = max(tp, tr)
        if spec.durations_s is not None:
            duration = spec.durations_s[k]
            blend = min(blend, duration / 2) if blend else duration / 4
        if duration <= 0.0:
            raise ConfigError(f"{where}.waypoints[{k + 1}]: same pose as the previous waypoint;"
                              f" give trajectory.durations_s for a dwell")
        segments.append((duration, min(0.5, blend / duration) or 0.25, dp, axis, angle))
    starts = np.concatenate([[0.0], np.cumsum([s[0] for s in segments])])
    t = np.linspace(0.0, starts[-1], task.n_samples)
    seg = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(segments) - 1)
    n = len(t)
    pos, vel, acc = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    rot, omega, omegad = np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    for k, (duration, blend, dp, axis, angle) in enumerate(segments):
        idx = np.nonzero(seg == k)[0]
        tau = np.clip((t[idx] - starts[k]) / duration, 0.0, 1.0)
        s, sd, sdd = _profile(spec.profile, tau, duration, blend)
        pos[idx] = poses[k][0] + s[:, None] * dp
        vel[idx] = sd[:, None] * dp
        acc[idx] = sdd[:, None] * dp
        w_axis = rots[k] @ axis * angle
        rot[idx] = rots[k] @ rodrigues(axis, s * angle)
        omega[idx] = sd[:, None] * w_axis
        omegad[idx] = sdd[:, None] * w_axis
    return Trajectory(t, pos, rot, vel, omega, acc, omegad)


def _rpy_rates_to_omega(rpy: np.ndarray, rpyd: np.ndarray) -> np.ndarray:
    """omega (world) = e_z yaw' + RotZ(yaw) e_y pitch' + RotZ(yaw) RotY(pitch) e_x roll'."""
    r, p, y = rpy.T
    rd, pd, yd = rpyd.T
    return np.stack([-np.sin(y) * pd + np.cos(y) * np.cos(p) * rd,
                     np.cos(y) * pd + np.sin(y) * np.cos(p) * rd,
                     yd - np.sin(p) * rd], axis=1)


def read_csv(task: Task, spec: CsvSamples) -> Trajectory:
    where = f"{task.source or task.name}: trajectory.csv ({spec.path.name})"
    try:
        lines = spec.path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{where}: cannot read ({exc})") from None
    columns = [c.strip() for c in lines[0].split(",")] if lines else []
    expected = ["t", "x", "y", "z", "roll", "pitch", "yaw"]
    if columns != expected:
        raise ConfigError(f"{where}: header must be {','.join(expected)}, got {lines[:1]}")
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        try:
            values = [float(c) for c in cells]
        except ValueError:
            raise ConfigError(f"{where}: row {number}: not a number in {line.strip()!r}") \
                from None
        if len(values) != 7 or not np.all(np.isfinite(values)):
            raise ConfigError(f"{where}: row {number}: need 7 finite numbers, got "
                              f"{line.strip()!r}")
        rows.append(values)
    if len(rows) < 3:
        raise ConfigError(f"{where}: need at least 3 rows of samples, got {len(rows)}")
    data = np.array(rows)
    t = data[:, 0]
    if np.any(np.diff(t) <= 0):
        raise ConfigError(f"{where}: column t must increase strictly")
    if task.dof is not TaskDoF.GENERAL and np.any(np.abs(data[:, 4:6]) > 1e-12):
        raise ConfigError(f"{where}: roll and pitch must be 0 for a {task.dof.value} task")
    pos = data[:, 1:4]
    rpy = np.unwrap(data[:, 4:7], axis=0)
    vel = np.gradient(pos, t, axis=0, edge_order=2)
    acc = np.gradient(vel, t, axis=0, edge_order=2)
    omega = _rpy_rates_to_omega(rpy, np.gradient(rpy, t, axis=0, edge_order=2))
    omegad = np.gradient(omega, t, axis=0, edge_order=2)
    rot = np.array([rot_rpy(*row) for row in rpy])
    return Trajectory(t, pos, rot, vel, omega, acc, omegad)


def build_trajectory(task: Task) -> Trajectory:
    """The sampled trajectory; checked against the task's environment (ConfigError)."""
    from .environment import check_trajectory
    if isinstance(task.trajectory, CsvSamples):
        traj = read_csv(task, task.trajectory)
    else:
        traj = sample_waypoints(task, task.trajectory)
    check_trajectory(task, traj)
    return traj
