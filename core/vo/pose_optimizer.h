#pragma once
// A camera pose from fixed 3D points and their image observations:
// Gauss-Newton on the left-perturbed pose with a Huber loss, in rounds that
// set aside the observations failing the chi-square test.

#include <vector>

#include <Eigen/Core>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/io/option_keys.h"

namespace trisense::core {

struct PoseObservation {
  Eigen::Vector3d point_in_world;
  Eigen::Vector2d normalized;  // undistorted x/z, y/z
  double sigma_px = 1.0;
  bool inlier = true;  // output
};

struct PoseOptimizerOptions {
  int rounds = 4;       // outlier-rejection rounds
  int iterations = 10;  // Gauss-Newton steps per round

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"rounds", "", "outlier-rejection rounds of the pose refinement", 1, 20}, o.rounds);
    v({"iterations", "", "Gauss-Newton steps per round", 1, 100}, o.iterations);
  }
  Status Check() const { return CheckOptions(*this); }
};

// Refines cam_from_world in place; returns the number of inliers. The
// camera's focal lengths weigh the normalised residuals in pixels.
int OptimizePose(Rigid3d& cam_from_world, std::vector<PoseObservation>& observations,
                 const CameraModel& camera, const PoseOptimizerOptions& options);

}  // namespace trisense::core
