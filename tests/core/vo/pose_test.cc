// Camera pose from 2D-3D correspondences: the robust Gauss-Newton refinement
// and PnP in RANSAC against a keyframe's points.
#include <gtest/gtest.h>

#include "core/vo/pose_optimizer.h"
#include "core/vo/relocalization.h"
#include "tests/core/vo/synthetic_views.h"

namespace trisense::core {
namespace {

const CameraModel kCamera = CameraModel::FromHfov(640, 480, 60.0);

TEST(PoseOptimizer, ConvergesFromAPerturbedGuessAndRejectsOutliers) {
  const std::vector<Eigen::Vector3d> pts = testing::Scene(false, 300, 5);
  const Rigid3d truth(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(0.05, -0.1, 0.2));
  std::mt19937 gen(4);
  std::normal_distribution<double> noise(0.0, 0.7);
  std::vector<PoseObservation> obs;
  for (size_t i = 0; i < pts.size(); ++i) {
    const std::optional<Eigen::Vector2d> px = kCamera.Project(truth * pts[i]);
    if (!px) continue;
    Eigen::Vector2d p = *px + Eigen::Vector2d(noise(gen), noise(gen));
    if (i % 5 == 0) p += Eigen::Vector2d(40.0, -25.0);  // 20 % gross outliers
    obs.push_back({pts[i], kCamera.PixelToNormalized(p), 1.0, true});
  }
  Rigid3d pose(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX())) * truth.rotation,
      truth.translation + Eigen::Vector3d(0.04, 0.03, -0.05));
  const int inliers = OptimizePose(pose, obs, kCamera, PoseOptimizerOptions());
  EXPECT_NEAR((pose.translation - truth.translation).norm(), 0.0, 0.003);
  EXPECT_LT(RotationAngleRad(pose.rotation, truth.rotation), 0.002);
  int flagged = 0;
  for (size_t i = 0; i < obs.size(); ++i) flagged += (i % 5 == 0) && !obs[i].inlier;
  EXPECT_GE(flagged, static_cast<int>(obs.size() / 5) - 1);
  EXPECT_GT(inliers, static_cast<int>(0.7 * obs.size()));
}

TEST(Relocalization, PnpFindsTheCameraWithoutAGuess) {
  const std::vector<Eigen::Vector3d> pts = testing::Scene(false, 400, 6);
  Map map;
  std::vector<int> kept;
  Features kf_features = testing::Project(pts, Rigid3d(), kCamera, 0.3, 60, &kept);
  map.AddKeyframe(0, Rigid3d(), kf_features);
  map.AddKeyframe(1, Rigid3d(), kf_features);  // a second view so each point has two observations
  for (size_t k = 0; k < kept.size(); ++k)
    map.AddPoint(pts[kept[k]], {{0, static_cast<int>(k)}, {1, static_cast<int>(k)}});
  const Rigid3d truth(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
                      Eigen::Vector3d(0.1, 0.05, 0.1));
  const Features image = testing::Project(pts, truth, kCamera, 0.5, 61);
  const Localization loc =
      LocalizeAgainstKeyframe(map, 0, image, kCamera, 30, RelocalizationOptions());
  ASSERT_TRUE(loc.ok);
  EXPECT_NEAR((loc.cam_from_world.translation - truth.translation).norm(), 0.0, 0.005);
  EXPECT_LT(RotationAngleRad(loc.cam_from_world.rotation, truth.rotation), 0.003);
  EXPECT_GT(loc.inliers.size(), 150u);
}

}  // namespace
}  // namespace trisense::core
