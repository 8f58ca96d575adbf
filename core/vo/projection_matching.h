#pragma once
// Matching map points to the features of an image by projecting them with a
// pose guess: each point takes the keypoint with the closest descriptor
// within a radius (scaled by its pyramid level), if clearly better than the
// runner-up; each keypoint keeps its best point.

#include <vector>

#include "core/geometry/camera_model.h"
#include "core/io/option_keys.h"
#include "core/vo/map.h"

namespace trisense::core {

struct ProjectedMatch {
  int point = 0;
  int keypoint = 0;
  int distance = 0;
};

struct ProjectionSearchOptions {
  // Search radius at pyramid level 0, pixels of a 640 px wide image (scaled
  // with the image's width, never below it).
  double radius_px = 12.0;
  int max_distance = 64;                              // Hamming
  double ratio = 0.8;                                 // best / second best
  const std::vector<char>* skip_keypoints = nullptr;  // keypoints that already have a point

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"radius_px", "px", "search radius at pyramid level 0 (per 640 px of width)", 0.5, 500},
      o.radius_px);
    v({"max_distance", "", "Hamming distance of a match", 1, 256}, o.max_distance);
    v({"ratio", "", "best / second-best descriptor distance", 0.1, 1.0}, o.ratio);
  }
  Status Check() const { return CheckOptions(*this); }
};

// `visible` (optional) receives the points that project into the image.
std::vector<ProjectedMatch> SearchByProjection(const Map& map, const std::vector<int>& point_ids,
                                               const Features& features,
                                               const Rigid3d& cam_from_world,
                                               const CameraModel& camera,
                                               const ProjectionSearchOptions& options,
                                               std::vector<int>* visible = nullptr);

}  // namespace trisense::core
