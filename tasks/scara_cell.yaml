# 3T1R pick-and-place in a work cell: the scara_pick_place motion (lift 0.15 m, carry 0.6 m
# while turning the part by 90 degrees, set it down) over a crate standing on the table
# between pick and place; the table top is the floor, and the robot must stay inside a
# cylindrical guard of radius 0.9 m.
name: scara_cell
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
environment:
  safety_distance_m: 0.01
  floor_z_m: -0.06                 # table top, 6 cm below the pick and place points
  obstacles:
    - {name: crate, kind: box, size_m: [0.25, 0.16, 0.14], position_m: [0.45, 0.0, 0.01]}
  installation_space: {kind: cylinder, position_m: [0.0, 0.0], radius_m: 0.9,
                       z_range_m: [-0.06, 0.8]}
bodies: {link_radius_m: 0.02, payload_radius_m: 0.03, self_collision: true}
