landmarks:
  - {x_m: 2.0, y_m: 0.0, yaw_deg: 0.0, length_m: 0.3, width_m: 0.6}
