#pragma once
// Where an image is, from the points of one keyframe and no pose guess:
// descriptor matches by brute force with a ratio test, PnP in RANSAC, then
// the robust pose refinement. Used to find the track again after losing it,
// and to recognise a place seen on an earlier pass.

#include <vector>

#include "core/geometry/camera_model.h"
#include "core/io/option_keys.h"
#include "core/vo/map.h"
#include "core/vo/pose_optimizer.h"
#include "core/vo/projection_matching.h"

namespace trisense::core {

struct Localization {
  bool ok = false;
  Rigid3d cam_from_world;
  std::vector<ProjectedMatch>
      inliers;  // map point and image keypoint pairs that agree with the pose
};

struct RelocalizationOptions {
  int max_distance = 50;  // Hamming distance of a brute-force match
  double ratio = 0.75;    // best / second best
  int ransac_iterations = 300;
  double ransac_error_px = 3.0;  // PnP inlier threshold (per 640 px of width)
  double ransac_confidence = 0.99;
  PoseOptimizerOptions pose;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"max_distance", "", "Hamming distance of a brute-force match", 1, 256}, o.max_distance);
    v({"ratio", "", "best / second-best descriptor distance", 0.1, 1.0}, o.ratio);
    v({"ransac_iterations", "", "PnP RANSAC iterations", 10, 100000}, o.ransac_iterations);
    v({"ransac_error_px", "px", "PnP inlier threshold (per 640 px of width)", 0.1, 50},
      o.ransac_error_px);
    v({"ransac_confidence", "", "PnP RANSAC confidence", 0.5, 0.99999}, o.ransac_confidence);
    v.Group("pose", o.pose);
  }
  Status Check() const { return CheckOptions(*this); }
};

Localization LocalizeAgainstKeyframe(const Map& map, int kf, const Features& features,
                                     const CameraModel& camera, int min_inliers,
                                     const RelocalizationOptions& options);

}  // namespace trisense::core
