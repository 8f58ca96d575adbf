#pragma once
// Bundle adjustment of keyframe poses and map points in Ceres: robust
// (Huber) reprojection errors, a chosen set of keyframes held fixed.

#include <set>

#include "core/geometry/camera_model.h"
#include "core/io/option_keys.h"
#include "core/vo/map.h"

namespace trisense::core {

struct BundleAdjustmentOptions {
  int max_iterations = 10;      // Levenberg-Marquardt iterations (each call sets its own)
  bool remove_outliers = true;  // drop observations failing the chi-square test afterwards

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"remove_outliers", "", "drop the observations failing the chi-square test after a solve"},
      o.remove_outliers);
  }
  Status Check() const { return CheckOptions(*this); }
};

struct BundleAdjustmentSummary {
  int keyframes = 0;
  int points = 0;
  int residuals = 0;
  int outliers_removed = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double seconds = 0.0;
};

// Optimises the keyframes in `free` and every good point they observe; the
// other keyframes that see those points enter held fixed. A monocular map has
// a 7-degree-of-freedom gauge (pose and scale), which the fixed keyframes
// take away: the caller leaves at least two keyframes that share points out
// of `free`.
BundleAdjustmentSummary BundleAdjust(Map& map, const CameraModel& camera, const std::set<int>& free,
                                     const BundleAdjustmentOptions& options);

}  // namespace trisense::core
