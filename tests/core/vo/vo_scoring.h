#pragma once
// Scoring a VO result against the simulator's truth, for the VO tests: ATE
// after a Sim(3) alignment, and the straight passes (frames moving along the
// deck's x) for per-pass scale and map reuse.

#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/alignment.h"
#include "core/image_edges/plate_detector.h"
#include "core/io/camera_dataset.h"
#include "core/io/rig.h"
#include "core/io/tum.h"
#include "core/vo/visual_odometry.h"
#include "core/vo/vo_dataset.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::core::testing {

// The VO over a dataset as the fusion runs it: each frame's plates (found by
// the plate detector, as the fusion finds them) marked as standing off the
// deck, so that the lens refinement leaves them out.
inline Expected<VoResult> RunVoAsFused(const std::filesystem::path& dataset,
                                       const VoOptions& options = VoOptions()) {
  Expected<CameraModel> camera = ReadCalib(dataset / "camera" / "calib.yaml");
  if (!camera.ok()) return camera.status();
  Expected<Rig> rig = ReadRig(dataset / "rig.yaml");
  if (!rig.ok()) return rig.status();
  const FrameImageFn plates = [&](size_t, const cv::Mat& bgr) {
    cv::Mat mask;
    DetectPlates(bgr, *camera, rig->landmarks, PlateDetectorOptions(), &mask);
    return mask;
  };
  return RunVisualOdometry(dataset, options, {}, plates);
}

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

// The shipped `scenario` at `seed`, simulated, tracked by the VO with its
// defaults on one thread and scored: expects at least `min_tracked` of the
// frames tracked, an ATE of at most `max_ate_fraction` of the path, and the
// last pass's scale within 2 % of the first's. The simulation is removed.
struct VoAccuracy {
  VoScore score;
  double last_vs_first_pct = 0.0;  // the last pass's scale against the first's
  int keyframes = 0;
  double frames_per_s = 0.0;
};
inline VoAccuracy CheckVoAccuracy(const std::string& scenario, int seed, double min_tracked,
                                  double max_ate_fraction) {
  cv::setNumThreads(1);
  const std::string tag = scenario + "_" + std::to_string(seed);
  const auto run = sim::SimulateOnce(scenario, tag, 0, {{"seed", std::to_string(seed)}});
  VoAccuracy a;
  const Expected<VoResult> r = RunVoAsFused(run / "dataset");
  EXPECT_TRUE(r.ok()) << r.status().message();
  if (!r.ok()) return a;
  a.score = Score(*r, ReadTum(run / "truth/camera_poses.tum").value());
  const VoScore& s = a.score;
  a.last_vs_first_pct =
      s.pass_scale.size() > 1 ? 100 * (s.pass_scale.back() / s.pass_scale.front() - 1) : 0.0;
  a.keyframes = r->stats.keyframes;
  a.frames_per_s = r->stats.frames / r->stats.wall_s;
  EXPECT_GE(s.tracked_fraction, min_tracked) << scenario << " seed " << seed;
  EXPECT_LE(s.ate_rmse_m, max_ate_fraction * s.path_m) << scenario << " seed " << seed;
  EXPECT_LT(std::abs(a.last_vs_first_pct), 2.0) << scenario << " seed " << seed;
  sim::RemoveSimulated(tag);
  return a;
}

}  // namespace trisense::core::testing
