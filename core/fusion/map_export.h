#pragma once
// Which map points the fused map can vouch for. A point's position is known
// from its observations: each one's ray from its camera (fused pose) pins it
// across the ray to the pixel's sigma at its distance, so with rays u_k from
// camera centres at distances d_k and angular sigmas s_k = sigma_px / f the
// point's information is
//   J = sum_k (I - u_k u_k^T) / (d_k s_k)^2,
// its covariance J^-1; a few rays from nearly one direction leave it long
// along them (a far point, a point seen from one place). A point is
// exported when it has at least `min_observations`, its largest 1 sigma is
// at most `max_sigma_m`, and its observations agree with it to
// `max_reprojection_px` (rms).

#include <vector>

#include <Eigen/Core>

#include "core/geometry/camera_model.h"
#include "core/io/option_keys.h"
#include "core/virtual_poses/virtual_poses.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

struct MapExportOptions {
  int min_observations = 3;
  double max_sigma_m = 0.01;
  double max_reprojection_px = 2.0;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"min_observations", "", "views a map point needs to be exported", 2, 1000},
      o.min_observations);
    v({"max_sigma_m", "m", "largest 1 sigma of an exported map point's position", 1e-5, 10.0},
      o.max_sigma_m);
    v({"max_reprojection_px", "px", "largest rms reprojection error of an exported point", 0.1,
       100.0},
      o.max_reprojection_px);
  }
  Status Check() const { return CheckOptions(*this); }
};

struct PointQuality {
  int observations = 0;
  double sigma_m = 0.0;          // the largest 1 sigma of its position (infinite: unknown)
  double reprojection_px = 0.0;  // rms over its observations
  bool trusted = false;
};

// Each point's quality (by point id; `points` NaN where unused) from the
// VO's observations and the fused track (`track_of_frame`: the track index
// of each VO frame, -1 without a pose).
std::vector<PointQuality> AssessPoints(const std::vector<Eigen::Vector3d>& points,
                                       const VoResult& vo, const CameraTrack& track,
                                       const std::vector<int>& track_of_frame,
                                       const CameraModel& camera, const MapExportOptions& options);

}  // namespace trisense::core
