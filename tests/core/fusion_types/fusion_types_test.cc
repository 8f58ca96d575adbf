// The track's geometry that every stage after the VO measures with: the
// length along the GPR origin's track of eqs. (2), (4), (8), and the GPR
// origin through T_cam_from_gpr, with hand-computed answers.
#include "core/fusion_types/fusion_types.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trisense::core {
namespace {

using Eigen::Vector3d;

TEST(TrackLength, PartialFirstWholeMiddlePartialLastSegments) {
  const std::vector<Vector3d> g = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {1, 2, 2}};
  // Half of the first segment, all of the second, a quarter of the third.
  EXPECT_NEAR(TrackLength(g, 0, 0.5, 2, 0.25), 0.5 + 2.0 + 0.5, 1e-12);
  EXPECT_NEAR(TrackLength(g, 2, 0.25, 0, 0.5), -3.0, 1e-12);
  // Within one segment.
  EXPECT_NEAR(TrackLength(g, 1, 0.25, 1, 0.75), 1.0, 1e-12);
  // To a frame itself (alpha 0), as the sync uses it.
  EXPECT_NEAR(TrackLength(g, 0, 0.5, 3, 0.0), 2.5 + 2.0, 1e-12);
}

TEST(GprOrigin, FullRigidTransformAndMapUnits) {
  // A camera at (1, 2, 3) looking straight down (its z along world -z), the
  // GPR origin 1 m along the optical axis and 0.1 m along the camera's x.
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  const Vector3d centre(1, 2, 3);
  const Rigid3d cam_from_world(down, -(down * centre));
  const Rigid3d cam_from_gpr(Eigen::Quaterniond::Identity(), Vector3d(0.1, 0, 1.0));
  // In metres (1 m per unit): the camera's x is world x, its z world -z.
  EXPECT_TRUE(GprOrigin(cam_from_world, cam_from_gpr, 1.0).isApprox(Vector3d(1.1, 2, 2), 1e-12));
  // A map at 2 m per unit: the same offset is half as many units.
  EXPECT_TRUE(GprOrigin(cam_from_world, cam_from_gpr, 2.0).isApprox(Vector3d(1.05, 2, 2.5), 1e-12));
}

TEST(GprTrack, EachPoseItsOrigin) {
  CameraTrack track;
  for (int k = 0; k < 3; ++k) {
    track.frame.push_back(k);
    track.t_s.push_back(0.1 * k);
    track.cam_from_world.push_back(
        Rigid3d(Eigen::Quaterniond::Identity(), Vector3d(-0.5 * k, 0.0, 0.0)));
  }
  const Rigid3d cam_from_gpr(Eigen::Quaterniond::Identity(), Vector3d(0, 0, 1.2));
  const std::vector<Vector3d> g = GprTrack(track, cam_from_gpr, 0.5);
  ASSERT_EQ(g.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(g[k].isApprox(GprOrigin(track.cam_from_world[k], cam_from_gpr, 0.5), 1e-15));
    EXPECT_NEAR(g[k].x(), 0.5 * k, 1e-12);
    EXPECT_NEAR(g[k].z(), 2.4, 1e-12);  // 1.2 m at 0.5 m per unit
  }
  EXPECT_NEAR(TrackLength(g, 0, 0.0, 2, 0.0), 1.0, 1e-12);
}

}  // namespace
}  // namespace trisense::core
