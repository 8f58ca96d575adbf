#pragma once
// Reprojection residual of a map point in a camera, in pixels per pixel
// standard deviation, on undistorted normalised coordinates:
//   r = S (x_obs - pi(p)),   p = R(q) X + t,   pi(p) = (p_x / p_z, p_y / p_z)
// with S = diag(fx, fy) / sigma, x_obs the keypoint's undistorted normalised
// position and sigma its pixel standard deviation. Parameter blocks: the
// camera's cam_from_world pose as one block, an Eigen quaternion (x y z w)
// then the translation (PoseManifold below), and the point. One block per
// pose, not two, halves the pose blocks the Schur complement has to address
// (each of its cells is looked up and locked). Jacobians are analytic:
//   dr/dp = -S dpi/dp,   dp/dX = R,   dp/dt = I,
//   dp/dv = -2w [X]x + 2 ((v.X) I + v X^T - 2 X v^T),   dp/dw = 2 v x X
// (the derivative of Eigen's q * X = X + 2w (v x X) + 2 v x (v x X), q = (v, w)).

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace trisense::core {

// The manifold of a pose block: the quaternion's and the translation's.
using PoseManifold =
    ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>;

class ReprojectionError : public ceres::SizedCostFunction<2, 7, 3> {
 public:
  ReprojectionError(const Eigen::Vector2d& observed_normalized, double fx, double fy,
                    double sigma_px)
      : observed_(observed_normalized), scale_x_(fx / sigma_px), scale_y_(fy / sigma_px) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  static ceres::CostFunction* Create(const Eigen::Vector2d& observed_normalized, double fx,
                                     double fy, double sigma_px) {
    return new ReprojectionError(observed_normalized, fx, fy, sigma_px);
  }

 private:
  Eigen::Vector2d observed_;
  double scale_x_;  // fx / sigma, pixels per normalised unit
  double scale_y_;
};

// Chi-square threshold of a 2D residual at 95 %, the outlier test of every
// reprojection (in units of the keypoint's sigma).
inline constexpr double kChi2Of2Dof95 = 5.991;

// The squared reprojection error of a point in the camera frame against its
// observation (undistorted normalised coordinates), in units of sigma_px:
// what the chi-square test compares with kChi2Of2Dof95. A point at or behind
// `min_depth` fails any test (1e9).
inline double ReprojectionChi2(const Eigen::Vector3d& x_in_cam, const Eigen::Vector2d& normalized,
                               double fx, double fy, double sigma_px, double min_depth = 0.0) {
  if (x_in_cam.z() <= min_depth) return 1e9;
  const double ex = fx * (normalized.x() - x_in_cam.x() / x_in_cam.z());
  const double ey = fy * (normalized.y() - x_in_cam.y() / x_in_cam.z());
  return (ex * ex + ey * ey) / (sigma_px * sigma_px);
}

}  // namespace trisense::core
