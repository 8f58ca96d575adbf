#include "core/geometry/rigid3.h"

#include <gtest/gtest.h>

namespace trisense::core {
namespace {

Rigid3d Sample(double a) {
  return Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d(1, -2, 0.5).normalized())),
                 Eigen::Vector3d(a, 2 * a, -a));
}

TEST(Rigid3d, ComposeAndInverseAgreeWithMatrices) {
  const Rigid3d a_from_b = Sample(0.4);
  const Rigid3d b_from_c = Sample(-1.1);
  const Eigen::Vector3d x(0.3, -0.7, 2.0);
  const Eigen::Vector4d xh(x.x(), x.y(), x.z(), 1.0);
  EXPECT_NEAR(
      ((a_from_b * b_from_c) * x - (a_from_b.Matrix() * b_from_c.Matrix() * xh).head<3>()).norm(),
      0, 1e-12);
  EXPECT_NEAR((a_from_b.Inverse() * (a_from_b * x) - x).norm(), 0.0, 1e-12);
}

TEST(Rigid3d, InterpolateHitsEndsAndMidpoint) {
  const Rigid3d a = Sample(0.2);
  const Rigid3d b = Sample(0.8);
  EXPECT_NEAR((Interpolate(a, b, 0.0).translation - a.translation).norm(), 0, 1e-12);
  EXPECT_NEAR(RotationAngleRad(Interpolate(a, b, 1.0).rotation, b.rotation), 0, 1e-9);
  const Rigid3d mid = Interpolate(a, b, 0.5);
  EXPECT_NEAR(RotationAngleRad(mid.rotation, a.rotation),
              RotationAngleRad(mid.rotation, b.rotation), 1e-9);
}

}  // namespace
}  // namespace trisense::core
