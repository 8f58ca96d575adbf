# One straight pass over two plates on a short deck: the fast case for tests.
# Field-like by default: calibration as a crew gets it, a consumer camera's
# timing and exposure, shadow, stains, worn plates, GPR clutter (each key in
# scenarios/README.md, "Field-like nuisance"). scenarios/ideal.yaml is the
# paper's survey in the idealised world.
seed: 1
deck:
  length_m: 4.0
  width_m: 3.0
  eps_r_sigma: 0.05            # permittivity along the deck: moisture and chlorides
  texture:
    wet_fraction: 0.05          # damp patches
    patch_count: 2              # repairs of a different mix
    oil_spot_count: 4           # oil spots and dark blotches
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
  calib_error_px: 0.3          # a checkerboard calibration: fx, fy, cx, cy to 0.3 px
  calib_error_k1: 0.005
  calib_error_k2: 0.005        # the rest of Brown-Conrady: k2, p1, p2 as a calibration leaves them
  calib_error_p1: 0.0003
  calib_error_p2: 0.0003
  timestamp_jitter_s: 0.002    # a USB camera's host timestamps
  dropped_frame_rate: 0.01
  exposure_s: 0.005            # 1/200 s: 2-2.5 mm of motion blur at the cart's speed
  gain_jitter: 0.03            # auto exposure
  vignetting: 0.2
  rolling_shutter_s: 0.02      # a USB camera's rolling shutter: 20 ms from the first row to the last
  jpeg_quality: 90             # its MJPEG compression
  defocus_px: 0.5              # focus a little soft
encoder:
  scale_error: 0.005
  slip_rate_per_m: 0.1
  slip_max_m: 0.015
gpr:
  scans_per_m: 390
  samples: 1024
  range_ns: 8.0
  center_freq_ghz: 1.6
  ringing: 0.1
  clutter: 0.3                 # aggregate and voids
rig:
  calib_error_m: 0.003         # a mirror-based camera-GPR calibration: 3 mm, 0.3 deg
  calib_error_deg: 0.3
lighting:
  cart_shadow: 0.6             # the cart's and mast's shadow, sun at 60 deg
landmarks.wear: 0.2             # plates a season on the deck
landmarks.glare: 0.05
# What `trisense gate` holds a study of this scenario at its shipped settings
# to (the CI accuracy gate, tests/eval/gate/accuracy_gate.sh; margins in
# scenarios/README.md).
gates:
  e_tri_pct.median: {max: 0.65}
  e_tri_pct.p95: {max: 1.3}
  success_rate: {min: 0.99}
  ate_gpr_m.rmse.median: {max: 0.012}
  tssm_error_mm.median.median: {max: 8}
