#pragma once
// What a new keyframe does to the map: new points triangulated with its
// neighbours, duplicates fused (this is also how a later pass joins the
// points of an earlier one), and weak points culled.

#include <vector>

#include "core/geometry/camera_model.h"
#include "core/vo/map.h"

namespace trisense::core {

// Median depth of the points a keyframe observes (its scene depth); 1 if none.
double MedianDepth(const Map& map, int kf);

// Triangulates the new keyframe's free keypoints against free keypoints of
// each neighbour: candidates along the epipolar segment of depths 0.4 to 2.5
// times the median depth, descriptor check, then DLT with the chi-square,
// depth and parallax checks. Returns the number of points made.
int TriangulateNewPoints(Map& map, int kf, const std::vector<int>& neighbours,
                         const CameraModel& camera);

// Projects `point_ids` into keyframe `kf` and fuses them with what they land
// on: a free keypoint gains the observation, a keypoint with another point
// merges the two (into the one with more observations). Returns the count.
int FusePoints(Map& map, int kf, const std::vector<int>& point_ids, const CameraModel& camera);

// Culls points made at least two keyframes ago that fewer than three
// keyframes see, or that were found in under a quarter of the frames they
// were visible in. Returns the number culled.
int CullPoints(Map& map, int current_kf);

}  // namespace trisense::core
