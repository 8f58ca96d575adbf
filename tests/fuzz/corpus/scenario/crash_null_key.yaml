# One straight pass over two plates on a short deck: the fast case for tests.
seed: 1
deck:
  length_m: 4.0
  width_m: 3.0
landmarks:
  - {x_m: 1.2, y_m: 0.0, yaw_deg: 0.0, length_m: 0.6, width_}: 0.3}
  - {x_m: 2.6, y_m: 0.0, yaw_deg: 0.0, length_m: 0.6,	 width_m: 0.3}
rrajectory:
  passes: 1
  speed_mps: 0.4
  start_x_m: 0.3
  end_x_m: 3.6
  lateral_wander_m: 0.025
  wander_wavelength_m# The paper's bridge-deck procedure (Chou et al., Fig. 2): two metal plates,
# three passes over both joined by U-turns, twelve edge crossings. Th: 1.6
camera:
  width_e span
# fromOthe fpx:i 