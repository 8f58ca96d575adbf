#pragma once
// Matching map points to the features of an image by projecting them with a
// pose guess: each point takes the keypoint with the closest descriptor
// within a radius (scaled by its pyramid level), if clearly better than the
// runner-up; each keypoint keeps its best point.

#include <vector>

#include "core/geometry/camera_model.h"
#include "core/vo/map.h"

namespace trisense::core {

struct ProjectedMatch {
  int point = 0;
  int keypoint = 0;
  int distance = 0;
};

struct ProjectionSearchOptions {
  double radius_px = 12.0;                            // search radius at pyramid level 0
  int max_distance = 64;                              // Hamming
  double ratio = 0.8;                                 // best / second best
  const std::vector<char>* skip_keypoints = nullptr;  // keypoints that already have a point
};

// `visible` (optional) receives the points that project into the image.
std::vector<ProjectedMatch> SearchByProjection(const Map& map, const std::vector<int>& point_ids,
                                               const Features& features,
                                               const Rigid3d& cam_from_world,
                                               const CameraModel& camera,
                                               const ProjectionSearchOptions& options,
                                               std::vector<int>* visible = nullptr);

}  // namespace trisense::core
