# 3T1R pick-and-place (the paper's motivating case): lift 0.15 m, carry 0.6 m while turning
# the part by 90 degrees about the vertical, set it down.
name: scara_pick_place
dof: 3T1R
trajectory:
  profile: quintic
  max_velocity_m_s: 1.5
  max_acceleration_m_s2: 6.0
  max_angular_velocity_rad_s: 3.0
  max_angular_acceleration_rad_s2: 12.0
  waypoints:          # [x, y, z, yaw] (m, m, m, rad)
    - [0.45, -0.3, 0.0, 0]
    - [0.45, -0.3, 0.15, 0]
    - [0.45, 0.3, 0.15, pi/2]
    - [0.45, 0.3, 0.0, pi/2]
n_samples: 1000
gravity_m_s2: [0, 0, -9.81]
payload: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kgm2: [0.001, 0, 0, 0.001, 0, 0.001]}
tool_offset_m: [0, 0, 0]
base: {x_m: [-0.3, 0.3], y_m: [-0.3, 0.3], z_m: [0.0, 0.5], yaw_free: true}
link_lengths: {a_m: [-0.6, 0.6], d_m: [-0.6, 0.6]}
joint_limits: {revolute_rad: [-2.97, 2.97], prismatic_m: [-0.5, 0.5]}
conditioning: {max_condition: 50, characteristic_length_m: 0.4}
objective: {effort: 1.0, size: 0.1, joint_velocity: 0.0, condition: 0.0, effort_reference_nm: 10}
solver: {starts: 8, candidates: 3, keypoints: 20, max_iter: 150, tol: 1.0e-6}
seed: 1
catalogs:
  motors: ../catalogs/motors.yaml
  gears: ../catalogs/gears.yaml
  linear_drives: ../catalogs/linear_drives.yaml
  tubes: ../catalogs/tubes.yaml
