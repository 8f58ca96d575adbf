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

// A camera moving at constant velocity (a screw about its direction of
// travel, so that k steps are exactly k times the translation) with the
// frame at t = 0.4 s dropped: the pose at 0.6 s follows from those at 0.0 and
// 0.2 s by the time elapsed, not by one frame's motion.
TEST(Rigid3d, ConstantVelocityExtrapolatesByTimeAcrossADroppedFrame) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
  const auto pose_at = [&](double t) {
    const double steps = t / 0.2;
    const Rigid3d step(Eigen::Quaterniond(Eigen::AngleAxisd(steps * 0.03, axis)),
                       steps * 0.1 * axis);
    return step * Sample(0.3);
  };
  const Rigid3d predicted = ExtrapolateConstantVelocity(pose_at(0.0), 0.0, pose_at(0.2), 0.2, 0.6);
  EXPECT_NEAR((predicted.translation - pose_at(0.6).translation).norm(), 0.0, 1e-9);
  EXPECT_NEAR(RotationAngleRad(predicted.rotation, pose_at(0.6).rotation), 0.0, 1e-9);
  // The next frame's pose, for comparison, is a whole frame's motion (0.1 m) away.
  EXPECT_GT((pose_at(0.4).translation - pose_at(0.6).translation).norm(), 0.09);
  // No time between the two poses: no velocity, the second pose.
  const Rigid3d still = ExtrapolateConstantVelocity(pose_at(0.0), 0.2, pose_at(0.2), 0.2, 0.6);
  EXPECT_NEAR((still.translation - pose_at(0.2).translation).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace trisense::core
