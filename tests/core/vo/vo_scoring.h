#pragma once
// Scoring a VO result against the simulator's truth, for the VO tests: ATE
// after a Sim(3) alignment, and the straight passes (frames moving along the
// deck's x) for per-pass scale and map reuse.

#include <vector>

#include "core/geometry/alignment.h"
#include "core/io/tum.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core::testing {

struct VoScore {
  double tracked_fraction = 0.0;
  double ate_rmse_m = 0.0;
  double path_m = 0.0;
  std::vector<double> pass_scale;  // Sim(3) scale fitted to each pass alone
  std::vector<int> pass_of_frame;  // -1 in turns
};

inline VoScore Score(const VoResult& r, const std::vector<StampedPose>& truth) {
  VoScore s;
  s.pass_of_frame.assign(truth.size(), -1);
  int pass = 0;
  double last_dir = 0.0;
  for (size_t i = 1; i < truth.size(); ++i) {
    const Eigen::Vector3d d =
        truth[i].world_from_sensor.translation - truth[i - 1].world_from_sensor.translation;
    s.path_m += d.norm();
    if (d.norm() < 1e-6) continue;
    const double dir = d.x() / d.norm();
    if (std::abs(dir) > 0.97) {
      if (last_dir != 0.0 && dir * last_dir < 0) ++pass;
      last_dir = dir > 0 ? 1 : -1;
      s.pass_of_frame[i] = pass;
    }
  }
  std::vector<Eigen::Vector3d> a, b;
  int tracked = 0;
  for (size_t i = 0; i < r.frames.size(); ++i) {
    if (!r.frames[i].has_pose()) continue;
    ++tracked;
    a.push_back(r.frames[i].cam_from_world.Inverse().translation);
    b.push_back(truth[i].world_from_sensor.translation);
  }
  s.tracked_fraction = static_cast<double>(tracked) / r.frames.size();
  const Sim3d sim = AlignUmeyama(a, b, true);
  double se = 0.0;
  for (size_t i = 0; i < a.size(); ++i) se += (sim * a[i] - b[i]).squaredNorm();
  s.ate_rmse_m = std::sqrt(se / a.size());
  for (int p = 0; p <= pass; ++p) {
    std::vector<Eigen::Vector3d> pa, pb;
    for (size_t i = 0; i < r.frames.size(); ++i) {
      if (s.pass_of_frame[i] == p && r.frames[i].has_pose()) {
        pa.push_back(r.frames[i].cam_from_world.Inverse().translation);
        pb.push_back(truth[i].world_from_sensor.translation);
      }
    }
    if (pa.size() >= 5) s.pass_scale.push_back(AlignUmeyama(pa, pb, true).scale);
  }
  return s;
}

}  // namespace trisense::core::testing
