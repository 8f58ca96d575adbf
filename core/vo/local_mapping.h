#pragma once
// What a new keyframe does to the map: new points triangulated with its
// neighbours, duplicates fused (this is also how a later pass joins the
// points of an earlier one), and weak points culled.

#include <vector>

#include "core/geometry/camera_model.h"
#include "core/io/option_keys.h"
#include "core/vo/map.h"
#include "core/vo/projection_matching.h"

namespace trisense::core {

struct LocalMappingOptions {
  // Triangulation: neighbours at least this baseline / median depth away,
  // candidates along the epipolar segment of depths near..far x the median
  // depth (with a slack in pixels), within so many sigmas of the epipolar
  // line, a descriptor check, and a parallax the point needs.
  double min_baseline = 0.02;
  double near_depth = 0.4;
  double far_depth = 2.5;
  double search_slack_px = 4.0;  // per 640 px of width
  double epipolar_sigmas = 2.0;
  int max_distance = 50;  // Hamming
  double ratio = 0.9;
  double min_parallax_deg = 1.0;
  // Fusing duplicates: the local map's points projected into the keyframe.
  ProjectionSearchOptions fuse = {3.0, 50, 1.0};
  // Culling: a point visible in at least cull_min_visible frames and found in
  // fewer than this share of them.
  int cull_min_visible = 8;
  double cull_min_found = 0.25;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"min_baseline", "", "a neighbour triangulates from this baseline / median depth", 0.0, 1.0},
      o.min_baseline);
    v({"near_depth", "", "nearest depth searched / median depth", 0.01, 1.0}, o.near_depth);
    v({"far_depth", "", "farthest depth searched / median depth", 1.0, 100}, o.far_depth);
    v({"search_slack_px", "px", "slack around the epipolar segment (per 640 px of width)", 0, 100},
      o.search_slack_px);
    v({"epipolar_sigmas", "", "keypoint sigmas a candidate may lie off the epipolar line", 0.1, 20},
      o.epipolar_sigmas);
    v({"max_distance", "", "Hamming distance of a triangulation match", 1, 256}, o.max_distance);
    v({"ratio", "", "best / second-best descriptor distance", 0.1, 1.0}, o.ratio);
    v({"min_parallax_deg", "deg", "parallax a new point needs", 0.0, 30}, o.min_parallax_deg);
    v.Group("fuse", o.fuse);
    v({"cull_min_visible", "frames", "frames a point must be visible in before it can be culled", 1,
       1000},
      o.cull_min_visible);
    v({"cull_min_found", "", "share of those frames it must be found in", 0.0, 1.0},
      o.cull_min_found);
  }
  Status Check() const { return CheckOptions(*this); }
};

// Median depth of the points a keyframe observes (its scene depth); 1 if none.
double MedianDepth(const Map& map, int kf);

// Triangulates the new keyframe's free keypoints against free keypoints of
// each neighbour: candidates along the epipolar segment of depths
// LocalMappingOptions::near_depth to far_depth times the median depth, descriptor check, then DLT
// with the chi-square, depth and parallax checks. Returns the number of points made.
int TriangulateNewPoints(Map& map, int kf, const std::vector<int>& neighbours,
                         const CameraModel& camera, const LocalMappingOptions& options);

// Projects `point_ids` into keyframe `kf` and fuses them with what they land
// on: a free keypoint gains the observation, a keypoint with another point
// merges the two (into the one with more observations). Returns the count.
int FusePoints(Map& map, int kf, const std::vector<int>& point_ids, const CameraModel& camera,
               const ProjectionSearchOptions& options);

// Culls points made at least two keyframes ago that fewer than three
// keyframes see, or that were found in under a quarter of the frames they
// were visible in (LocalMappingOptions::cull_*). Returns the number culled.
int CullPoints(Map& map, int current_kf, const LocalMappingOptions& options);

}  // namespace trisense::core
