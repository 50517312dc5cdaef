# A small planar task for end-to-end tests: short trajectory, few starts, a small GA budget.
name: tiny_planar
dof: 2T1R
trajectory:
  profile: quintic
  max_velocity_m_s: 1.0
  max_acceleration_m_s2: 4.0
  waypoints:
    - [0.55, 0.05, -pi/2]
    - [0.55, 0.25, -pi/2]
    - [0.25, 0.25, -1.17]
n_samples: 100
gravity_m_s2: [0, -9.81, 0]
payload: {mass_kg: 0.5, com_m: [0, 0, 0], inertia_kgm2: [0.001, 0, 0, 0.001, 0, 0.001]}
tool_offset_m: [0.1, 0, 0]
base: {x_m: [-0.3, 0.3], y_m: [-0.3, 0.5], z_m: [0, 0], yaw_free: true}
link_lengths: {a_m: [-0.6, 0.6], d_m: [-0.6, 0.6]}
solver: {starts: 3, candidates: 1, keypoints: 10, max_iter: 150}
drivetrain: {population: 16, generations: 12, stall_generations: 6}
seed: 3
