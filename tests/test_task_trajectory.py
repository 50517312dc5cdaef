"""Sampled trajectories: waypoints reached at rest, derivatives agree with finite differences,
limits respected, CSV samples reproduce the poses they were written from."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from synth_cli.errors import ConfigError
from synth_cli.task import CsvSamples, Profile, build_trajectory, load_task, rot_rpy
from synth_cli.task.trajectory import QUINTIC_PEAK_ACCELERATION, QUINTIC_PEAK_VELOCITY

TASKS = Path(__file__).resolve().parent.parent / "tasks"


def _omega_fd(traj):
    """Angular velocity from central differences of R: (R(t+h) - R(t-h)) / 2h R(t)^T."""
    r, t = traj.rotation, traj.t_s
    w = (r[2:] - r[:-2]) / (t[2:] - t[:-2])[:, None, None] @ r[1:-1].transpose(0, 2, 1)
    return np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]], axis=1)


@pytest.mark.parametrize("name", ["planar_pick_place", "scara_pick_place", "handling_3t3r"])
def test_quintic_derivatives_match_finite_differences(name):
    traj = build_trajectory(load_task(TASKS / f"{name}.yaml"))
    t = traj.t_s
    for value, rate in ((traj.position_m, traj.velocity_m_s),
                        (traj.velocity_m_s, traj.acceleration_m_s2),
                        (traj.angular_velocity_rad_s, traj.angular_acceleration_rad_s2)):
        fd = np.gradient(value, t, axis=0)
        scale = np.abs(rate).max()
        # first-order error where the jerk jumps (at the waypoints): dt * jerk / 2, up to 1 %
        assert np.abs(fd[1:-1] - rate[1:-1]).max() < 2e-2 * scale
        assert np.median(np.abs(fd[1:-1] - rate[1:-1])) < 1e-4 * scale
    w_fd = _omega_fd(traj)
    scale = np.abs(traj.angular_velocity_rad_s).max()
    assert np.abs(w_fd - traj.angular_velocity_rad_s[1:-1]).max() < 2e-3 * scale
    # rotations stay orthonormal
    eye = traj.rotation @ traj.rotation.transpose(0, 2, 1)
    assert np.abs(eye - np.eye(3)).max() < 1e-12


def test_waypoints_are_reached_at_rest_and_limits_hold():
    task = load_task(TASKS / "handling_3t3r.yaml")
    spec = task.trajectory
    traj = build_trajectory(task)
    # the first and last samples are the first and last waypoints
    first, last = spec.poses[0], spec.poses[-1]
    assert np.allclose(traj.position_m[0], first[:3]) and np.allclose(traj.position_m[-1], last[:3])
    assert np.allclose(traj.rotation[0], rot_rpy(*first[3:]), atol=1e-12)
    assert np.allclose(traj.rotation[-1], rot_rpy(*last[3:]), atol=1e-12)
    assert np.abs(traj.twist[[0, -1]]).max() < 1e-12
    speed = np.linalg.norm(traj.velocity_m_s, axis=1)
    accel = np.linalg.norm(traj.acceleration_m_s2, axis=1)
    omega = np.linalg.norm(traj.angular_velocity_rad_s, axis=1)
    assert speed.max() <= spec.max_velocity_m_s * (1 + 1e-9)
    assert accel.max() <= spec.max_acceleration_m_s2 * (1 + 1e-9)
    assert omega.max() <= spec.max_angular_velocity_rad_s * (1 + 1e-9)
    # one of the limits is reached (time-optimal segments), up to the sampling
    ratios = [speed.max() / spec.max_velocity_m_s, accel.max() / spec.max_acceleration_m_s2,
              omega.max() / spec.max_angular_velocity_rad_s]
    assert max(ratios) > 0.98


def test_segment_durations_closed_form():
    task = load_task(TASKS / "scara_pick_place.yaml")
    spec = task.trajectory
    # quintic: T = max(15/8 L / v, sqrt(10/sqrt(3) L / a)) for translation and rotation
    expected = 0.0
    for a, b in zip(spec.poses[:-1], spec.poses[1:]):
        length = float(np.linalg.norm(np.subtract(b[:3], a[:3])))
        angle = abs(b[3] - a[3])
        expected += max(QUINTIC_PEAK_VELOCITY * length / spec.max_velocity_m_s,
                        math.sqrt(QUINTIC_PEAK_ACCELERATION * length / spec.max_acceleration_m_s2),
                        QUINTIC_PEAK_VELOCITY * angle / spec.max_angular_velocity_rad_s,
                        math.sqrt(QUINTIC_PEAK_ACCELERATION * angle
                                  / spec.max_angular_acceleration_rad_s2))
    assert build_trajectory(task).t_s[-1] == pytest.approx(expected, rel=1e-12)
    # trapezoidal, long move: T = L / v + v / a
    trap = dataclasses.replace(spec, profile=Profile.TRAPEZOIDAL,
                               poses=((0, 0, 0, 0), (1.0, 0, 0, 0)),
                               max_velocity_m_s=0.5, max_acceleration_m_s2=2.0)
    traj = build_trajectory(dataclasses.replace(task, trajectory=trap))
    assert traj.t_s[-1] == pytest.approx(1.0 / 0.5 + 0.5 / 2.0)
    assert np.abs(traj.velocity_m_s[:, 0]).max() == pytest.approx(0.5, rel=1e-3)
    assert np.abs(traj.acceleration_m_s2[:, 0]).max() == pytest.approx(2.0)
    # explicit durations override the limits
    timed = dataclasses.replace(spec, durations_s=(1.0, 2.0, 0.5))
    assert build_trajectory(dataclasses.replace(task, trajectory=timed)).t_s[-1] == 3.5


def test_coinciding_waypoints_need_a_duration():
    task = load_task(TASKS / "scara_pick_place.yaml")
    spec = dataclasses.replace(task.trajectory, poses=((0.4, 0, 0, 0), (0.4, 0, 0, 0)))
    with pytest.raises(ConfigError, match=r"waypoints\[1\]: same pose"):
        build_trajectory(dataclasses.replace(task, trajectory=spec))


def test_csv_samples_reproduce_the_written_poses(tmp_path):
    task = load_task(TASKS / "handling_3t3r.yaml")
    ref = build_trajectory(dataclasses.replace(task, n_samples=400))
    r = ref.rotation  # ZYX angles of each sample (pitch stays inside +-pi/2 here)
    pitch = -np.arcsin(np.clip(r[:, 2, 0], -1, 1))
    roll = np.arctan2(r[:, 2, 1], r[:, 2, 2])
    yaw = np.arctan2(r[:, 1, 0], r[:, 0, 0])
    rows = np.column_stack([ref.t_s, ref.position_m, roll, pitch, yaw])
    path = tmp_path / "samples.csv"
    np.savetxt(path, rows, delimiter=",", header="t,x,y,z,roll,pitch,yaw", comments="")
    traj = build_trajectory(dataclasses.replace(task, trajectory=CsvSamples(path)))
    assert traj.n == 400
    assert np.abs(traj.position_m - ref.position_m).max() < 1e-15
    assert np.abs(traj.rotation - ref.rotation).max() < 1e-12
    inner = slice(5, -5)
    for got, want, tol in ((traj.velocity_m_s, ref.velocity_m_s, 1e-3),
                           (traj.angular_velocity_rad_s, ref.angular_velocity_rad_s, 1e-3),
                           (traj.acceleration_m_s2, ref.acceleration_m_s2, 3e-2)):
        assert np.abs(got[inner] - want[inner]).max() < tol * np.abs(want).max()


def test_csv_problems_name_the_file(tmp_path):
    task = load_task(TASKS / "scara_pick_place.yaml")
    path = tmp_path / "bad.csv"
    path.write_text("t,x,y,z\n0,0,0,0\n")
    with pytest.raises(ConfigError, match=r"trajectory.csv \(bad.csv\): header must be"):
        build_trajectory(dataclasses.replace(task, trajectory=CsvSamples(path)))
    path.write_text("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n1,0,0,0,0,0,0\n")
    with pytest.raises(ConfigError, match="column t must increase strictly"):
        build_trajectory(dataclasses.replace(task, trajectory=CsvSamples(path)))
    path.write_text("t,x,y,z,roll,pitch,yaw\n0,0,0,0,0.1,0,0\n1,0,0,0,0,0,0\n2,0,0,0,0,0,0\n")
    with pytest.raises(ConfigError, match="roll and pitch must be 0 for a 3T1R task"):
        build_trajectory(dataclasses.replace(task, trajectory=CsvSamples(path)))
