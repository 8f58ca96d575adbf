// `fuse --vo-import`: another system's trajectory (TUM), points and pixel
// observations, matched to frames.csv by timestamp; frames without a pose
// are lost, observations become normalised rays through calib.yaml.
#include "core/vo/vo_import.h"

#include <gtest/gtest.h>

#include "core/io/file_util.h"
#include "tests/test_util.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

std::vector<FrameRecord> Frames() {
  std::vector<FrameRecord> f;
  for (int k = 0; k < 5; ++k) f.push_back({k, 0.2 * k, "images/x.png"});
  return f;
}

TEST(VoImport, MatchesFramesByTimestampAndMarksTheRestLost) {
  const fs::path dir = testing::TempDir("vo_import_match");
  // Frames 0, 1 and 3, stamped within 1 ms; frame 4's pose is 5 ms off.
  ASSERT_TRUE(WriteTextFile(dir / "trajectory.tum",
                            "# t tx ty tz qx qy qz qw\n0.0 0 0 0 0 0 0 1\n0.2004 0.1 0 0 0 0 0 1\n"
                            "0.6 0.3 0 0 0 0 0 1\n0.805 0.4 0 0 0 0 0 1\n")
                  .ok());
  const CameraModel camera;
  const VoResult r = ImportVisualOdometry(dir, camera, Frames()).value();
  ASSERT_EQ(r.frames.size(), 5u);
  EXPECT_TRUE(r.frames[0].has_pose());
  EXPECT_TRUE(r.frames[1].has_pose());
  EXPECT_FALSE(r.frames[2].has_pose());
  EXPECT_TRUE(r.frames[3].has_pose());
  EXPECT_FALSE(r.frames[4].has_pose());
  EXPECT_EQ(r.stats.tracked, 3);
  // The file holds T_W_from_cam; the result cam_from_world.
  EXPECT_NEAR(r.frames[3].cam_from_world.translation.x(), -0.3, 1e-12);
}

TEST(VoImport, ObservationsBecomeNormalisedRays) {
  const fs::path dir = testing::TempDir("vo_import_obs");
  ASSERT_TRUE(WriteTextFile(dir / "trajectory.tum", "0.0 0 0 0 0 0 0 1\n0.2 0.1 0 0 0 0 0 1\n").ok());
  ASSERT_TRUE(WriteTextFile(dir / "points.csv", "id,x,y,z\n17,0.5,0.25,2\n").ok());
  ASSERT_TRUE(
      WriteTextFile(dir / "observations.csv", "frame,point,u_px,v_px\n0,17,444.5,302\n").ok());
  const CameraModel camera;  // fx = fy = 500, cx = 319.5, cy = 239.5, no distortion
  const VoResult r = ImportVisualOdometry(dir, camera, Frames()).value();
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_DOUBLE_EQ(r.points[0].z(), 2.0);
  ASSERT_EQ(r.frames[0].observations.size(), 1u);
  EXPECT_EQ(r.frames[0].observations[0].point, 0);
  EXPECT_NEAR(r.frames[0].observations[0].normalized.x(), 0.25, 1e-9);
  EXPECT_NEAR(r.frames[0].observations[0].normalized.y(), 0.125, 1e-9);
}

TEST(VoImport, BadFoldersAreNamedErrors) {
  const CameraModel camera;
  const fs::path empty = testing::TempDir("vo_import_empty");
  EXPECT_FALSE(ImportVisualOdometry(empty, camera, Frames()).ok());  // no trajectory.tum
  ASSERT_TRUE(WriteTextFile(empty / "trajectory.tum", "# nothing\n").ok());
  const auto none = ImportVisualOdometry(empty, camera, Frames());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("no poses"), std::string::npos);
  const fs::path bad = testing::TempDir("vo_import_bad");
  ASSERT_TRUE(WriteTextFile(bad / "trajectory.tum", "0.0 0 0 0 0 0 0 1\n").ok());
  ASSERT_TRUE(WriteTextFile(bad / "points.csv", "id,x,y,z\n1,0,0,1\n").ok());
  ASSERT_TRUE(WriteTextFile(bad / "observations.csv", "frame,point,u_px,v_px\n9,1,1,1\n").ok());
  const auto r = ImportVisualOdometry(bad, camera, Frames());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("observations.csv:2"), std::string::npos);
}

}  // namespace
}  // namespace trisense::core
