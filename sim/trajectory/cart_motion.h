#pragma once
// The cart's motion in time: the speed profile along the CartPath (jitter,
// slower in turns, a gentle start), the body's small roll and pitch, and the
// rigid rig that carries the camera on its mast and the GPR antenna at the
// ground. Truth can be sampled at any time.

#include <cstdint>
#include <vector>

#include "core/geometry/rigid3.h"
#include "sim/scenario/scenario.h"
#include "sim/trajectory/cart_path.h"

namespace trisense::sim {

class CartMotion {
 public:
  CartMotion(const Scenario& scenario);

  const CartPath& path() const { return path_; }
  const DeckSurface& surface() const { return surface_; }
  double duration_s() const { return duration_s_; }

  // True path length of the GPR origin at time t (monotone).
  double PathLengthAt(double t_s) const;
  // Time at which the GPR origin has travelled s (inverse of PathLengthAt).
  double TimeAtPathLength(double s_m) const;

  // Pose of the GPR frame (origin at the antenna's ground contact, x forward,
  // y left, z up) in the deck frame at time t.
  core::Rigid3d DeckFromGpr(double t_s) const;
  core::Rigid3d DeckFromCamera(double t_s) const { return DeckFromGpr(t_s) * gpr_from_camera_; }
  // The true, fixed rig extrinsics.
  const core::Rigid3d& gpr_from_camera() const { return gpr_from_camera_; }

 private:
  DeckSurface surface_;
  CartPath path_;
  double dt_s_ = 0.001;
  std::vector<double> s_at_step_;  // path length at t = i * dt
  double duration_s_ = 0.0;
  core::Rigid3d gpr_from_camera_;
  // Tilt wobble: sums of sinusoids in time.
  double roll_amp_[3], roll_period_[3], roll_phase_[3];
  double pitch_amp_[3], pitch_period_[3], pitch_phase_[3];
};

// The true T_gpr_from_cam: camera centre camera.height_m above the deck, the
// GPR origin rig.gpr_offset ahead/left of its nadir; optical axis down (tilted
// forward by camera.pitch_deg),
// image up pointing forward.
core::Rigid3d RigGprFromCamera(const Scenario& scenario);

}  // namespace trisense::sim
