# 3T3R handling path: take a part facing down, carry it 0.6 m sideways and 0.2 m up while
# tilting it by 0.5 rad and turning it by 0.7 rad, then hand it over at a third pose.
# handling_3t3r with a floor: the robot stands on it (its base bodies, link 0, are not
# checked against it); every moving body stays 1 cm above it.
name: handling_3t3r_floor
dof: 3T3R
trajectory:
  profile: quintic
  max_velocity_m_s: 1.0
  max_acceleration_m_s2: 4.0
  max_angular_velocity_rad_s: 2.0
  max_angular_acceleration_rad_s2: 8.0
  waypoints:          # [x, y, z, roll, pitch, yaw] (m, rad), R = RotZ(yaw) RotY(pitch) RotX(roll)
    - [0.5, -0.3, 0.3, pi, 0, 0]
    - [0.5, 0.3, 0.5, pi, 0.5, 0.7]
    - [0.3, 0.3, 0.4, 2.5, 0.3, pi/2]
n_samples: 1000
gravity_m_s2: [0, 0, -9.81]
payload: {mass_kg: 1.0, com_m: [0, 0, 0.05], inertia_kgm2: [0.002, 0, 0, 0.002, 0, 0.001]}
tool_offset_m: [0, 0, 0.1]
base: {x_m: [-0.2, 0.2], y_m: [-0.2, 0.2], z_m: [0, 0], yaw_free: true}
link_lengths: {a_m: [-0.8, 0.8], d_m: [-0.8, 0.8]}
joint_limits: {revolute_rad: [-2.97, 2.97], prismatic_m: [-0.6, 0.6]}
conditioning: {max_condition: 50, characteristic_length_m: 0.5}
objective: {effort: 1.0, size: 0.1, joint_velocity: 0.0, condition: 0.0, effort_reference_nm: 10}
solver: {starts: 8, candidates: 3, keypoints: 20, max_iter: 150, tol: 1.0e-6}
seed: 1
catalogs:
  motors: ../catalogs/motors.yaml
  gears: ../catalogs/gears.yaml
  linear_drives: ../catalogs/linear_drives.yaml
  tubes: ../catalogs/tubes.yaml
environment:
  safety_distance_m: 0.01
  floor_z_m: 0.0
