# A whole deck: 40 m x 3.6 m surveyed in six lanes 0.6 m apart (the GPR's
# lanes cover the width), driven back and forth, with three plates in each
# lane (eighteen), a crown at the centreline, a grade and a crest curve, the
# transverse joints every 10 m. The map's accuracy over a real-sized deck.
# Field-like (scenarios/README.md, "Field-like nuisance").
seed: 1
deck:
  length_m: 40.0
  width_m: 3.6
  cross_slope: 0.02            # a crown: 2 % each side of the centreline
  crown_y_m: 0.0
  grade: 0.015                 # 1.5 % up along the deck
  vertical_curve_m: 3000       # on a crest curve of 3 km radius
  joint_step_m: 0.002          # the transverse joints' height mismatch
  eps_r_sigma: 0.05            # permittivity along the deck: moisture and chlorides
  texture:
    joint_spacing_m: 10.0
    crack_count: 30
    wet_fraction: 0.05          # damp patches
    patch_count: 3              # repairs of a different mix
    oil_spot_count: 6           # oil spots and dark blotches
landmarks:
  - {x_m: 4.0, y_m: -1.48, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 16.0, y_m: -1.48, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 28.0, y_m: -1.48, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 8.0, y_m: -0.88, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 20.0, y_m: -0.88, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 32.0, y_m: -0.88, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 12.0, y_m: -0.28, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 24.0, y_m: -0.28, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 36.0, y_m: -0.28, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 4.0, y_m: 0.32, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 16.0, y_m: 0.32, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 28.0, y_m: 0.32, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 8.0, y_m: 0.92, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 20.0, y_m: 0.92, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 32.0, y_m: 0.92, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 12.0, y_m: 1.52, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 24.0, y_m: 1.52, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
  - {x_m: 36.0, y_m: 1.52, yaw_deg: 0.0, length_m: 0.6, width_m: 0.3}
trajectory:
  passes: 6
  speed_mps: 0.5
  start_x_m: 1.0
  end_x_m: 39.0
  line_y_m: -1.5
  pass_spacing_m: 0.6
  turn_radius_m: 0.5
  turn_speed_factor: 0.7
  speed_jitter: 0.08
  lateral_wander_m: 0.025
  wander_wavelength_m: 1.2
  tilt_jitter_deg: 0.3
camera:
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
  turn_slip_factor: 6.0
gpr:
  ringing: 0.1
  clutter: 0.3                 # aggregate and voids
rig:
  calib_error_m: 0.003         # a mirror-based camera-GPR calibration: 3 mm, 0.3 deg
  calib_error_deg: 0.3
lighting:
  cart_shadow: 0.6             # the cart's and mast's shadow, sun at 60 deg
landmarks.wear: 0.2             # plates a season on the deck
landmarks.glare: 0.05
