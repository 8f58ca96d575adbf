#include "core/vo/reprojection_error.h"

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <memory>

#include "core/geometry/camera_model.h"

namespace trisense::core {
namespace {

TEST(ReprojectionError, AnalyticJacobianMatchesNumericDifferentiation) {
  const std::unique_ptr<ceres::CostFunction> cost(
      ReprojectionError::Create({0.12, -0.07}, 554.0, 560.0, 1.44));
  const PoseManifold pose_manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&pose_manifold, nullptr};
  ceres::NumericDiffOptions numeric;
  const ceres::GradientChecker checker(cost.get(), &manifolds, numeric);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.3 + 0.4 * trial, Eigen::Vector3d(1, -2, 0.5 + trial).normalized()));
    double pose[7] = {q.x(), q.y(), q.z(), q.w(), 0.1 * trial, -0.2, 1.5};
    double point[3] = {0.3, -0.1 * trial, 0.8};
    const double* parameters[] = {pose, point};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;
  }
}

TEST(ReprojectionError, ResidualIsTheWeightedImageError) {
  const CameraModel camera = CameraModel::FromHfov(640, 480, 60.0);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));
  const Eigen::Vector3d t(0.1, 0.0, 0.3), x(0.2, -0.3, 1.4);
  const Eigen::Vector3d p = q * x + t;
  const Eigen::Vector2d observed(p.x() / p.z() + 0.01, p.y() / p.z() - 0.02);
  const std::unique_ptr<ceres::CostFunction> cost(
      ReprojectionError::Create(observed, camera.fx, camera.fy, 2.0));
  double pose[7] = {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
  const double* parameters[] = {pose, x.data()};
  double r[2];
  ASSERT_TRUE(cost->Evaluate(parameters, r, nullptr));
  EXPECT_NEAR(r[0], camera.fx * 0.01 / 2.0, 1e-9);
  EXPECT_NEAR(r[1], -camera.fy * 0.02 / 2.0, 1e-9);
}

}  // namespace
}  // namespace trisense::core
