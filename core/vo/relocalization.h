#pragma once
// Where an image is, from the points of one keyframe and no pose guess:
// descriptor matches by brute force with a ratio test, PnP in RANSAC, then
// the robust pose refinement. Used to find the track again after losing it,
// and to recognise a place seen on an earlier pass.

#include <vector>

#include "core/geometry/camera_model.h"
#include "core/vo/map.h"
#include "core/vo/projection_matching.h"

namespace trisense::core {

struct Localization {
  bool ok = false;
  Rigid3d cam_from_world;
  std::vector<ProjectedMatch>
      inliers;  // map point and image keypoint pairs that agree with the pose
};

Localization LocalizeAgainstKeyframe(const Map& map, int kf, const Features& features,
                                     const CameraModel& camera, int min_inliers);

}  // namespace trisense::core
