# One straight pass over two plates on a short deck: the fast case for tests.
seed: 1
deck:
  length_m: 4.0
  width_m: 3.0
landmarks:
  - {x_m: 1.2, y_m: 0.0, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 2.6, y_m: 0.0, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
trajectory:
  passes: 1
  speed_mps: 0.4
  start_x_m: 0.3
  end_x_m: 3.6
  lateral_wander_m: 0.025
  wander_wavelength_m: 1.6
camera:
  width_px: 640
  height_px: 480
  hfov_deg: 60.0
  fps: 5.0
  height_m: 1.2
encoder:
  scale_error: 0.005
  slip_rate_per_m: 0.1
  slip_max_m: 0.015
gpr:
  scans_per_m: 390
  samples: 1024
  range_ns: 8.0
  center_freq_ghz: 1.6
# What `trisense gate` holds a study of this scenario at its shipped settings
# to (the CI accuracy gate, tests/eval/gate/accuracy_gate.sh; margins in
# scenarios/README.md).
gates:
  e_tri_pct.median: {max: 0.65}
  e_tri_pct.p95: {max: 1.3}
  success_rate: {min: 0.99}
  ate_gpr_m.rmse.median: {max: 0.008}
  tssm_error_mm.median.median: {max: 6}
