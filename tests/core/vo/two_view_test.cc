#include "core/vo/two_view.h"

#include <gtest/gtest.h>

#include "tests/core/vo/synthetic_views.h"

namespace trisense::core {
namespace {

const CameraModel kCamera = CameraModel::FromHfov(640, 480, 60.0);

Rigid3d Motion() {
  // Forward along the deck and a small turn, as between two survey frames.
  return Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 0.1, 1.0).normalized())),
      Eigen::Vector3d(0.02, -0.12, 0.01));
}

// The two-view motion is a linear estimate from noisy matches (0.5 px), before
// any bundle adjustment: good to a few tenths of a degree.
void ExpectMotion(const TwoViewResult& r, const Rigid3d& truth, double min_depth,
                  double max_depth) {
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(RotationAngleRad(r.cam2_from_cam1.rotation, truth.rotation) * 180 / M_PI, 0.5);
  const double angle = std::acos(std::clamp(
      r.cam2_from_cam1.translation.normalized().dot(truth.translation.normalized()), -1.0, 1.0));
  EXPECT_LT(angle * 180 / M_PI, 2.5);
  // The points, at the true translation's scale, lie where the scene is.
  const double scale = truth.translation.norm();
  ASSERT_GT(r.points.size(), 100u);
  // (Far points carry a few per cent of depth noise: allow 5 % of them outside.)
  int outside = 0;
  for (const Eigen::Vector3d& x : r.points)
    outside += x.z() * scale < 0.9 * min_depth || x.z() * scale > 1.1 * max_depth;
  EXPECT_LT(outside, 0.05 * r.points.size());
}

TEST(TwoView, PlanarSceneInitialisesThroughTheHomography) {
  const std::vector<Eigen::Vector3d> pts = testing::Scene(true, 600, 1);
  const Features a = testing::Project(pts, Rigid3d(), kCamera, 0.5, 10);
  const Features b = testing::Project(pts, Motion(), kCamera, 0.5, 11);
  const TwoViewResult r = InitializeTwoView(a, b, kCamera, TwoViewOptions());
  EXPECT_TRUE(r.homography) << "R_H = " << r.score_ratio;
  ExpectMotion(r, Motion(), 1.2, 1.2);
  // The triangulated points lie on the plane (up to scale): their depths
  // spread only by the noise, about 1 % here.
  double mean = 0.0, var = 0.0;
  for (const auto& x : r.points) mean += x.z() / r.points.size();
  for (const auto& x : r.points) var += std::pow(x.z() - mean, 2) / r.points.size();
  EXPECT_LT(std::sqrt(var) / mean, 0.02);
}

TEST(TwoView, GeneralSceneInitialisesThroughTheEssentialMatrix) {
  const std::vector<Eigen::Vector3d> pts = testing::Scene(false, 600, 2);
  const Features a = testing::Project(pts, Rigid3d(), kCamera, 0.5, 20);
  const Features b = testing::Project(pts, Motion(), kCamera, 0.5, 21);
  const TwoViewResult r = InitializeTwoView(a, b, kCamera, TwoViewOptions());
  EXPECT_FALSE(r.homography) << "R_H = " << r.score_ratio;
  ExpectMotion(r, Motion(), 0.6, 2.0);
}

TEST(TwoView, RefusesWithoutParallax) {
  const std::vector<Eigen::Vector3d> pts = testing::Scene(false, 600, 3);
  const Rigid3d pure_rotation(Eigen::Quaterniond(Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitY())),
                              Eigen::Vector3d::Zero());
  const Features a = testing::Project(pts, Rigid3d(), kCamera, 0.5, 30);
  const Features b = testing::Project(pts, pure_rotation, kCamera, 0.5, 31);
  EXPECT_FALSE(InitializeTwoView(a, b, kCamera, TwoViewOptions()).ok);
}

}  // namespace
}  // namespace trisense::core
