#pragma once
// Monocular initialisation from two views, ORB-SLAM style: match the
// features, fit a homography and a fundamental matrix, score both by their
// symmetric transfer errors and pick the homography when the scene is
// planar (R_H = S_H / (S_H + S_F) > 0.45). The chosen model's motions
// (four for H, four for F's essential matrix) are tried by triangulating the
// inliers; one must clearly win, with enough points and enough parallax.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/io/option_keys.h"
#include "core/vo/features.h"

namespace trisense::core {

struct TwoViewOptions {
  double search_radius_px = 120.0;   // where a feature may have moved, per 640 px of image width
  int max_descriptor_distance = 50;  // Hamming
  double ratio = 0.9;                // best / second-best descriptor distance
  int min_matches = 100;
  int min_points = 60;             // triangulated points the winner must have
  double min_parallax_deg = 1.0;   // median parallax of the triangulated points
  double homography_ratio = 0.45;  // R_H above this: homography
  // Of a homography's two best motions, the one whose plane faces the first
  // camera within this angle wins a tie (the deck under a downward camera;
  // 0: a tie fails).
  double facing_plane_deg = 30.0;
  // RANSAC of the two models: inlier thresholds in pixels (per 640 px of
  // width), the homography's iterations, and the confidence of both.
  double homography_ransac_px = 2.0;
  double fundamental_ransac_px = 1.0;
  int homography_ransac_iterations = 2000;
  double ransac_confidence = 0.999;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"search_radius_px", "px",
       "how far a feature may move between the two views (per 640 px of width)", 5, 2000},
      o.search_radius_px);
    v({"max_descriptor_distance", "", "Hamming distance of a match", 1, 256},
      o.max_descriptor_distance);
    v({"ratio", "", "best / second-best descriptor distance", 0.1, 1.0}, o.ratio);
    v({"min_matches", "", "matches the two views need", 8, 5000}, o.min_matches);
    v({"min_points", "", "triangulated points the winning model needs", 8, 5000}, o.min_points);
    v({"min_parallax_deg", "deg", "median parallax of those points", 0.01, 30}, o.min_parallax_deg);
    v({"homography_ratio", "", "R_H above this: the homography wins", 0.0, 1.0},
      o.homography_ratio);
    v({"facing_plane_deg", "deg",
       "a homography's tie goes to the motion whose plane faces the camera within this angle "
       "(0: a tie fails)",
       0, 89},
      o.facing_plane_deg);
    v({"homography_ransac_px", "px", "homography RANSAC inlier threshold (per 640 px of width)",
       0.1, 50},
      o.homography_ransac_px);
    v({"fundamental_ransac_px", "px",
       "fundamental matrix RANSAC inlier threshold (per 640 px of width)", 0.1, 50},
      o.fundamental_ransac_px);
    v({"homography_ransac_iterations", "", "homography RANSAC iterations", 10, 100000},
      o.homography_ransac_iterations);
    v({"ransac_confidence", "", "RANSAC confidence of both models", 0.5, 0.99999},
      o.ransac_confidence);
  }
  Status Check() const { return CheckOptions(*this); }
};

struct TwoViewResult {
  bool ok = false;
  std::string reason;                        // why not, when !ok
  bool out_of_reach = false;                 // too few matches: later views will have fewer
  bool homography = false;                   // which model won
  double score_ratio = 0.0;                  // R_H
  Rigid3d cam2_from_cam1;                    // translation of unit length
  std::vector<std::pair<int, int>> matches;  // keypoints (view 1, view 2) of each point
  std::vector<Eigen::Vector3d> points;       // in the first camera's frame
  double median_parallax_deg = 0.0;
};

// Features matched between two views: best descriptor within the search radius,
// ratio test, one-to-one.
// `pixel_scale`: CameraModel::PixelScale() on images wider than 640 px, else
// 1; the search radius is per 640 px.
std::vector<std::pair<int, int>> MatchForInitialization(const Features& a, const Features& b,
                                                        double pixel_scale,
                                                        const TwoViewOptions& o);

TwoViewResult InitializeTwoView(const Features& first, const Features& second,
                                const CameraModel& camera, const TwoViewOptions& options);

}  // namespace trisense::core
