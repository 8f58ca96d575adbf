#pragma once
// A camera pose from fixed 3D points and their image observations:
// Gauss-Newton on the left-perturbed pose with a Huber loss, in rounds that
// set aside the observations failing the chi-square test.

#include <vector>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"

namespace trisense::core {

struct PoseObservation {
  Eigen::Vector3d point_in_world;
  Eigen::Vector2d normalized;  // undistorted x/z, y/z
  double sigma_px = 1.0;
  bool inlier = true;  // output
};

struct PoseOptimizerOptions {
  double fx = 500.0;  // focal lengths, pixels (to weigh normalised residuals)
  double fy = 500.0;
  int rounds = 4;       // outlier-rejection rounds
  int iterations = 10;  // Gauss-Newton steps per round
};

// Refines cam_from_world in place; returns the number of inliers.
int OptimizePose(Rigid3d& cam_from_world, std::vector<PoseObservation>& observations,
                 const PoseOptimizerOptions& options);

}  // namespace trisense::core
