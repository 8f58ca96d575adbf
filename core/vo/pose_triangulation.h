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
#include "core/io/status.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

struct PoseTriangulationOptions {
  int pairs = 12;             // frame pairs, spread over the posed frames
  int frame_gap = 2;          // posed frames between the two of a pair
  double ratio = 0.8;         // Lowe's ratio test on descriptor distances
  double max_error_px = 2.0;  // reprojection error in both views
  double min_parallax_deg = 0.5;
};

// Points in the poses' frame and units; `camera_dir` holds frames.csv's images.
Expected<std::vector<Eigen::Vector3d>> TriangulateWithPoses(
    const std::filesystem::path& camera_dir, const std::vector<FrameRecord>& frames,
    const VoResult& vo, const ExtractorOptions& extractor,
    const PoseTriangulationOptions& options = {});

}  // namespace trisense::core
