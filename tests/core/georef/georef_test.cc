// Every GPR scan gets the pose of the frames whose synchronised scans
// bracket it, interpolated, carried to the antenna by T_cam_from_gpr;
// scans outside the frames' span take the nearest frame's, and they and the
// scans across frames without a pose are flagged as not posed.
#include "core/georef/georef.h"

#include <gtest/gtest.h>

namespace trisense::core {
namespace {

using Eigen::Vector3d;

const Eigen::Quaterniond kDown(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));

CameraTrack Track(const std::vector<Vector3d>& centres) {
  CameraTrack t;
  for (size_t k = 0; k < centres.size(); ++k) {
    t.frame.push_back(static_cast<int>(k));
    t.t_s.push_back(0.2 * k);
    t.cam_from_world.push_back(Rigid3d(kDown, -(kDown * centres[k])));
  }
  return t;
}

TEST(Georeference, InterpolatesBetweenBracketingFrames) {
  const CameraTrack track = Track({{0, 0, 1.2}, {0.1, 0, 1.2}, {0.3, 0.02, 1.2}});
  FrameSync sync;
  sync.scan = {10.0, 20.0, 40.0};
  sync.l_m = {0.1, 0.2, 0.4};
  // The antenna 3 cm ahead of the camera's nadir, on the deck.
  const Rigid3d cam_from_gpr(kDown, Vector3d(0.03, 0, 1.2));
  const std::vector<GeorefScan> scans = Georeference(50, 100.0, track, sync, cam_from_gpr);
  ASSERT_EQ(scans.size(), 50u);
  EXPECT_EQ(scans[15].j, 15);
  EXPECT_DOUBLE_EQ(scans[15].l_m, 0.15);
  // Scan 15: half-way between frames 0 and 1; scan 30: half-way between 1 and 2.
  EXPECT_TRUE(scans[15].world_from_gpr.translation.isApprox(Vector3d(0.08, 0, 0), 1e-12));
  EXPECT_TRUE(scans[30].world_from_gpr.translation.isApprox(Vector3d(0.23, 0.01, 0), 1e-12));
  EXPECT_TRUE(scans[15].posed);
  // The antenna frame is the deck's: cam_from_gpr undoes the camera's turn.
  EXPECT_TRUE(scans[30].world_from_gpr.rotation.isApprox(Eigen::Quaterniond::Identity(), 1e-12));
  // Before the first frame's scan and after the last: clamped and flagged.
  EXPECT_FALSE(scans[5].posed);
  EXPECT_TRUE(scans[5].world_from_gpr.translation.isApprox(Vector3d(0.03, 0, 0), 1e-12));
  EXPECT_FALSE(scans[45].posed);
  EXPECT_TRUE(scans[45].world_from_gpr.translation.isApprox(Vector3d(0.33, 0.02, 0), 1e-12));
  EXPECT_TRUE(scans[40].posed);
}

TEST(Georeference, ScansAcrossFramesWithoutAPoseAreNotPosed) {
  // Dataset frames 0, 1 and 4 have poses; 2 and 3 had none (VO lost).
  CameraTrack track = Track({{0, 0, 1.2}, {0.1, 0, 1.2}, {0.4, 0, 1.2}});
  track.frame = {0, 1, 4};
  FrameSync sync;
  sync.scan = {10.0, 20.0, 50.0};
  sync.l_m = {0.1, 0.2, 0.5};
  const std::vector<GeorefScan> scans = Georeference(55, 100.0, track, sync, Rigid3d());
  EXPECT_TRUE(scans[15].posed);
  EXPECT_TRUE(scans[20].posed);
  EXPECT_FALSE(scans[21].posed);
  EXPECT_FALSE(scans[49].posed);
  EXPECT_TRUE(scans[50].posed);
  EXPECT_FALSE(scans[51].posed);
}

TEST(Georeference, StandingCartDoesNotStepBack) {
  // Frame 2's scan rounds a little below frame 1's: scans stay in order.
  const CameraTrack track = Track({{0, 0, 1.2}, {0.1, 0, 1.2}, {0.1, 0, 1.2}, {0.3, 0, 1.2}});
  FrameSync sync;
  sync.scan = {10.0, 20.0, 19.9, 40.0};
  sync.l_m = {0.1, 0.2, 0.199, 0.4};
  const std::vector<GeorefScan> scans = Georeference(45, 100.0, track, sync, Rigid3d());
  double previous = -1.0;
  for (int j = 10; j <= 40; ++j) {
    const double x = scans[j].world_from_gpr.translation.x();
    EXPECT_GE(x, previous - 1e-12) << "scan " << j;
    previous = x;
  }
}

TEST(Georeference, NothingWithoutSync) {
  EXPECT_TRUE(Georeference(10, 100.0, Track({{0, 0, 1.2}}), FrameSync(), Rigid3d()).empty());
}

}  // namespace
}  // namespace trisense::core
