# A 32 m deck with six plates, surveyed in two passes: scale drift and map
# reuse over a long span.
seed: 1
deck:
  length_m: 32.0
  width_m: 3.6
  texture:
    joint_spacing_m: 8.0
    crack_count: 24
landmarks:
  - {x_m: 3.0, y_m: 0.02, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 8.0, y_m: 0.02, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 13.0, y_m: 0.02, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 18.0, y_m: 0.02, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 23.0, y_m: 0.02, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 28.0, y_m: 0.02, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
trajectory:
  passes: 2
  speed_mps: 0.5
  start_x_m: 1.5
  end_x_m: 30.5
  pass_spacing_m: 0.04
  turn_radius_m: 0.5
  turn_speed_factor: 0.7
camera:
  fps: 5.0
  height_m: 1.2
encoder:
  scale_error: 0.005
  slip_rate_per_m: 0.1
  slip_max_m: 0.015
  turn_slip_factor: 6.0
