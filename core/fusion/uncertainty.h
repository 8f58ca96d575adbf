#pragma once
// Uncertainty, a documented approximation (docs/outputs.md, "Uncertainty"):
// each TSSM's along-track localisation (the GPR's scan spacing, uniform, and
// half a pixel of the camera's edge at the GPR origin's depth), the
// encoder's scale, whose error scales every distance (the crew's wheel
// calibration, or with the plate size the plate edges' scatter,
// PlateSizeScaleSigma), and the wheel's random walk (its slips, rig.yaml;
// none once the plate size measures the distances and G is weighed by the
// encoder's noise). A position relative to the first TSSM's GPR origin, as
// its camera pose places it, also carries the rig's calibration (rig.yaml's
// 1 sigma of T_cam_from_gpr: a fixed offset of every GPR origin) and the
// camera's pitch error at that pose, which tilts the track about it
// (VoPitchSigma): at distance d, sqrt(2 edge^2 + (scale d)^2 + walk^2 d +
// rig^2 + (rotation d)^2); the first TSSM's own, sqrt(edge^2 + rig^2).

#include <Eigen/Core>

#include "core/fusion/fusion_run.h"

namespace trisense::core {

struct UncertaintyModel {
  double edge_sigma_m = 0.0;
  double scale_sigma = 0.0;
  double walk_sigma_m_per_sqrt_m = 0.0;
  double rig_sigma_m = 0.0;
  double rotation_sigma_rad = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the first TSSM's GPR origin
  double RelativeSigma(const Eigen::Vector3d& x) const {
    const double d = (x - origin).norm();
    return std::sqrt(2.0 * edge_sigma_m * edge_sigma_m + scale_sigma * scale_sigma * d * d +
                     walk_sigma_m_per_sqrt_m * walk_sigma_m_per_sqrt_m * d +
                     rig_sigma_m * rig_sigma_m + rotation_sigma_rad * rotation_sigma_rad * d * d);
  }
  double OriginSigma() const { return std::hypot(edge_sigma_m, rig_sigma_m); }
};

// The camera's and the GPR's localisation of a TSSM along the track, 1 sigma, metres.
double EdgeSigma(const FusionRun& r);

// The run's model (and its figures in fusion.json's "uncertainty").
UncertaintyModel Uncertainty(FusionRun& r);

}  // namespace trisense::core
