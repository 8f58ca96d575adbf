#include "core/fusion/uncertainty.h"

#include <algorithm>
#include <cmath>

namespace trisense::core {

namespace {

// The camera's plate-edge localisation, 1 sigma (the uncertainty's model).
constexpr double kEdgeSigmaPx = 0.5;
// The plate size fixes the scale no better than this (relative).
constexpr double kMinScaleSigma = 1e-4;

// The rig calibration's 1 sigma at a GPR origin: the translation's on each
// axis, and the rotation's about the two axes across the lever arm.
double RigSigma(const Rig& rig) {
  const double lever = rig.cam_from_gpr.translation.norm() * rig.cam_from_gpr_sigma_rad;
  return std::sqrt(3.0 * rig.cam_from_gpr_sigma_m * rig.cam_from_gpr_sigma_m + 2.0 * lever * lever);
}

// The camera's pitch error at one pose (about the lateral axis: it tilts
// the track up or down about that pose), from how far each pose's
// orientation departs from the mean of its neighbours' (white noise of
// sigma leaves a residual of sigma sqrt(1.5); the cart's own slow sway leaves
// little). Its heading's error is not measured so: the cart's own yaw, in
// its wander and turns, changes from frame to frame far more.
double VoPitchSigma(const CameraTrack& track, const Eigen::Vector3d& up) {
  double sum = 0.0;
  int n = 0;
  for (size_t i = 1; i + 1 < track.cam_from_world.size(); ++i) {
    if (track.frame[i + 1] - track.frame[i - 1] != 2) continue;
    const Eigen::Quaterniond before = track.cam_from_world[i - 1].rotation.conjugate();
    const Eigen::Quaterniond here = track.cam_from_world[i].rotation.conjugate();
    const Eigen::Quaterniond after = track.cam_from_world[i + 1].rotation.conjugate();
    const Eigen::Vector3d along = track.cam_from_world[i + 1].Inverse().translation -
                                  track.cam_from_world[i - 1].Inverse().translation;
    const Eigen::Vector3d across = up.cross(along);
    if (across.norm() <= 1e-9) continue;
    const Eigen::AngleAxisd residual(here * before.slerp(0.5, after).conjugate());
    const Eigen::Vector3d rv = residual.angle() * residual.axis();
    sum += std::pow(rv.dot(across.normalized()), 2);
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n / 1.5) : 0.0;
}

}  // namespace

// A TSSM's along-track localisation, 1 sigma: the GPR's scan spacing
// (uniform) and half a pixel of the camera's edge at the GPR origin's depth.
double EdgeSigma(const FusionRun& r) {
  const State& s = r.s;
  const double depth_m = s.rig.cam_from_gpr.translation.norm();
  return std::hypot(1.0 / (r.scans_per_m * std::sqrt(12.0)), kEdgeSigmaPx * depth_m / s.camera.fx);
}

UncertaintyModel Uncertainty(FusionRun& r) {
  const State& s = r.s;
  const double edge_sigma_m = EdgeSigma(r);
  double scale_sigma = s.rig.encoder_scale_sigma;
  double walk_sigma = s.rig.encoder_walk_sigma_m_per_sqrt_m;
  std::string scale_source = "rig.yaml encoder.scale_sigma";
  // With the plate size on a single edge, no scatter: the wheel's calibration stays the scale's.
  if (r.options.use_plate_size && r.s.plate_scale.sigma >= 0.0) {
    if (r.s.g_measured) walk_sigma = 0.0;  // the camera measures the distances
    scale_sigma = std::max(kMinScaleSigma, r.s.plate_scale.sigma);
    scale_source = "plate size";
  }
  r.report["uncertainty"] = {{"tssm_sigma_m", edge_sigma_m},
                             {"encoder_scale_sigma", scale_sigma},
                             {"encoder_scale_sigma_from", scale_source},
                             {"encoder_walk_sigma_m_per_sqrt_m", walk_sigma},
                             {"encoder_turn_walk_sigma_m_per_sqrt_m",
                              walk_sigma > 0.0 && s.rig.encoder_turn_walk_sigma_m_per_sqrt_m > 0.0
                                  ? s.rig.encoder_turn_walk_sigma_m_per_sqrt_m
                                  : walk_sigma}};
  if (r.options.use_plate_size) {
    r.report["uncertainty"]["plate_edges"] = r.s.plate_scale.edges;
    r.report["uncertainty"]["plate_edges_effective"] = r.s.plate_scale.effective_edges;
  }
  const double rig_sigma = RigSigma(s.rig);
  const double rotation_sigma = VoPitchSigma(s.track, s.plates.deck_normal);
  r.report["uncertainty"]["rig_sigma_m"] = rig_sigma;
  r.report["uncertainty"]["vo_pitch_sigma_rad"] = rotation_sigma;
  return {edge_sigma_m, scale_sigma,    walk_sigma,
          rig_sigma,    rotation_sigma, s.tssms.front().crossing.gpr};
}

}  // namespace trisense::core
