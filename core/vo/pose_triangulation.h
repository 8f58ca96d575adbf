#pragma once
// Map points for an external-SLAM import that brought a trajectory and no
// map: ORB features matched between pairs of nearby posed frames and
// triangulated with the imported poses. The fusion takes the deck's plane
// from them (plate sightings are grouped where they fall on it); they add no
// reprojections to eq. (10), which holds such frames by the between-frame
// term instead.

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "core/io/camera_dataset.h"
#include "core/io/option_keys.h"
#include "core/io/status.h"
#include "core/vo/features.h"

namespace trisense::core {

struct VoResult;

struct PoseTriangulationOptions {
  int pairs = 12;             // frame pairs, spread over the posed frames
  int frame_gap = 2;          // posed frames between the two of a pair
  double ratio = 0.8;         // Lowe's ratio test on descriptor distances
  double max_error_px = 2.0;  // reprojection error in both views (per 640 px of width)
  double min_parallax_deg = 0.5;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"pairs", "", "frame pairs an import without a map triangulates, spread over its poses", 1,
       1000},
      o.pairs);
    v({"frame_gap", "frames", "posed frames between the two of a pair", 1, 100}, o.frame_gap);
    v({"ratio", "", "best / second-best descriptor distance", 0.1, 1.0}, o.ratio);
    v({"max_error_px", "px", "reprojection error in both views (per 640 px of width)", 0.1, 50},
      o.max_error_px);
    v({"min_parallax_deg", "deg", "parallax a point needs", 0.0, 30}, o.min_parallax_deg);
  }
  Status Check() const { return CheckOptions(*this); }
};

// Points in the poses' frame and units; `camera_dir` holds frames.csv's images.
Expected<std::vector<Eigen::Vector3d>> TriangulateWithPoses(
    const std::filesystem::path& camera_dir, const std::vector<FrameRecord>& frames,
    const VoResult& vo, const ExtractorOptions& extractor, const PoseTriangulationOptions& options);

}  // namespace trisense::core
