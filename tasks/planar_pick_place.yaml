# 2T1R pick-and-place in a vertical plane: the motion plane is the world x-y plane and gravity
# points along -y, so y is "up". The gripper points down (yaw -pi/2 turns the tool, which lies
# along x of the last joint frame, to -y) and turns by 0.4 rad while it carries the part.
name: planar_pick_place
dof: 2T1R
trajectory:
  profile: quintic
  max_velocity_m_s: 1.0
  max_acceleration_m_s2: 4.0
  max_angular_velocity_rad_s: 2.0
  max_angular_acceleration_rad_s2: 8.0
  waypoints:          # [x, y, yaw] (m, m, rad)
    - [0.55, 0.05, -pi/2]
    - [0.55, 0.25, -pi/2]
    - [0.15, 0.25, -1.17]
    - [0.15, 0.05, -1.17]
n_samples: 1000
gravity_m_s2: [0, -9.81, 0]
payload: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kgm2: [0.001, 0, 0, 0.001, 0, 0.001]}
tool_offset_m: [0.1, 0, 0]
base: {x_m: [-0.3, 0.3], y_m: [-0.3, 0.5], z_m: [0, 0], yaw_free: true}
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
