// `fuse --vo-import`: another system's trajectory (TUM), points and pixel
// observations, matched to frames.csv by timestamp; frames without a pose
// are lost, observations become normalised rays through calib.yaml.
#include "core/vo/vo_import.h"

#include <gtest/gtest.h>

#include <sqlite3.h>

#include <map>

#include "core/io/file_util.h"
#include "core/io/stella_map.h"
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
  ASSERT_TRUE(
      WriteTextFile(dir / "trajectory.tum", "0.0 0 0 0 0 0 0 1\n0.2 0.1 0 0 0 0 0 1\n").ok());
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

TEST(VoImport, ReadsOrbSlam3Trajectories) {
  const fs::path dir = testing::TempDir("vo_import_orbslam3");
  ASSERT_TRUE(
      WriteTextFile(dir / "KeyFrameTrajectory.txt", "0.2 0.1 0 0 0 0 0 1\n0.8 0.4 0 0 0 0 0 1\n")
          .ok());
  const CameraModel camera;
  VoResult r = ImportVisualOdometry(dir, camera, Frames()).value();
  EXPECT_EQ(r.system, "ORB-SLAM3 (keyframes)");
  EXPECT_EQ(r.stats.tracked, 2);
  EXPECT_EQ(r.frames[0].status, FrameStatus::kNotInitialized);  // before the first pose
  ASSERT_EQ(r.stats.lost_spans.size(), 1u);
  EXPECT_EQ(r.stats.lost_spans[0], std::make_pair(2, 3));
  // CameraTrajectory.txt (every frame) is preferred when both are there.
  ASSERT_TRUE(WriteTextFile(dir / "CameraTrajectory.txt",
                            "0 0 0 0 0 0 0 1\n0.2 0.1 0 0 0 0 0 1\n0.4 0.2 0 0 0 0 0 1\n")
                  .ok());
  r = ImportVisualOdometry(dir, camera, Frames()).value();
  EXPECT_EQ(r.system, "ORB-SLAM3");
  EXPECT_EQ(r.stats.tracked, 3);
}

// A stella_vslam map database with the tables and columns stella_vslam 0.6
// writes (map_database_io_sqlite3.cc: keyframes, landmarks, associations;
// blobs little-endian), made here with two keyframes and three landmarks.
void WriteStellaDb(const fs::path& path, const CameraModel& camera) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.string().c_str(), &db), SQLITE_OK);
  const auto exec = [&](const char* sql) {
    ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sql;
  };
  exec(
      "CREATE TABLE keyframes(id INTEGER PRIMARY KEY, src_frm_id INTEGER, ts REAL, cam BLOB, "
      "orb_params BLOB, pose_cw BLOB, n_keypts INTEGER, undist_keypts BLOB, x_rights BLOB, "
      "depths BLOB, descs BLOB, n_markers INTEGER, markers BLOB)");
  exec(
      "CREATE TABLE landmarks(id INTEGER PRIMARY KEY, first_keyfrm INTEGER, pos_w BLOB, "
      "ref_keyfrm INTEGER, n_vis INTEGER, n_fnd INTEGER)");
  exec("CREATE TABLE associations(id INTEGER PRIMARY KEY, lm_ids BLOB)");
  const std::vector<Eigen::Vector3d> landmarks = {
      {0.5, 0.25, 2}, {-0.4, 0.1, 2.2}, {0.1, -0.3, 1.8}};
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO landmarks(id, pos_w) VALUES(?, ?)", -1, &st, nullptr);
  for (size_t i = 0; i < landmarks.size(); ++i) {
    sqlite3_bind_int64(st, 1, 100 + static_cast<long long>(i));
    sqlite3_bind_blob(st, 2, landmarks[i].data(), 24, SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_reset(st);
  }
  sqlite3_finalize(st);
  // Keyframes at frames 1 and 3 (t = 0.2, 0.6 s), camera x = 0.1 m and 0.3 m.
  sqlite3_prepare_v2(
      db, "INSERT INTO keyframes(id, ts, pose_cw, n_keypts, undist_keypts) VALUES(?, ?, ?, ?, ?)",
      -1, &st, nullptr);
  sqlite3_stmt* as = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO associations(id, lm_ids) VALUES(?, ?)", -1, &as, nullptr);
  for (int k = 0; k < 2; ++k) {
    Eigen::Matrix4d cw = Eigen::Matrix4d::Identity();
    cw(0, 3) = -(0.1 + 0.2 * k);
    std::vector<unsigned char> keypoints;
    std::vector<std::int32_t> ids;
    for (size_t i = 0; i < landmarks.size() + 1; ++i) {  // one more keypoint, seeing nothing
      const Eigen::Vector3d x =
          i < landmarks.size() ? landmarks[i] + cw.block<3, 1>(0, 3) : Eigen::Vector3d(0, 0, 1);
      const float kp[5] = {static_cast<float>(camera.fx * x.x() / x.z() + camera.cx),
                           static_cast<float>(camera.fy * x.y() / x.z() + camera.cy), 31.f, 0.f,
                           1.f};
      const std::int32_t ints[2] = {0, -1};
      const auto* a = reinterpret_cast<const unsigned char*>(kp);
      const auto* b = reinterpret_cast<const unsigned char*>(ints);
      keypoints.insert(keypoints.end(), a, a + 20);
      keypoints.insert(keypoints.end(), b, b + 8);
      ids.push_back(i < landmarks.size() ? 100 + static_cast<std::int32_t>(i) : -1);
    }
    sqlite3_bind_int64(st, 1, k);
    sqlite3_bind_double(st, 2, 0.2 + 0.4 * k);
    sqlite3_bind_blob(st, 3, cw.data(), 128, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st, 4, static_cast<long long>(ids.size()));
    sqlite3_bind_blob(st, 5, keypoints.data(), static_cast<int>(keypoints.size()),
                      SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_reset(st);
    sqlite3_bind_int64(as, 1, k);
    sqlite3_bind_blob(as, 2, ids.data(), static_cast<int>(4 * ids.size()), SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(as), SQLITE_DONE);
    sqlite3_reset(as);
  }
  sqlite3_finalize(st);
  sqlite3_finalize(as);
  sqlite3_close(db);
}

TEST(VoImport, ReadsAStellaVslamMapDatabase) {
  const fs::path dir = testing::TempDir("vo_import_stella");
  CameraModel camera;
  camera.k1 = -0.05;  // stella's keypoints are undistorted: calib's distortion must not apply
  WriteStellaDb(dir / "map.db", camera);
  ASSERT_TRUE(WriteTextFile(dir / "frame_trajectory.txt",
                            "0.2 0.1 0 0 0 0 0 1\n0.4 0.2 0 0 0 0 0 1\n0.6 0.3 0 0 0 0 0 1\n")
                  .ok());
  const VoResult r = ImportVisualOdometry(dir, camera, Frames()).value();
  EXPECT_EQ(r.system, "stella_vslam");
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_TRUE(r.frames[1].keyframe);
  EXPECT_FALSE(r.frames[2].keyframe);
  EXPECT_TRUE(r.frames[2].observations.empty());
  ASSERT_EQ(r.frames[3].observations.size(), 3u);
  // Each observation is the landmark's ray from that keyframe's pose.
  for (int f : {1, 3}) {
    for (const FrameObservation& o : r.frames[f].observations) {
      const Eigen::Vector3d x = r.frames[f].cam_from_world * r.points[o.point];
      EXPECT_LT((o.normalized - Eigen::Vector2d(x.x() / x.z(), x.y() / x.z())).norm(), 1e-6);
    }
  }
}

TEST(VoImport, ReadsWhatARealStellaVslamRunWrote) {
  const fs::path stella = fs::path(TRISENSE_SOURCE_DIR) / ".." / "shared" / "data" / "stella";
  ASSERT_TRUE(fs::exists(stella / "pb4404_map.db")) << stella;
  const StellaMap map = ReadStellaMap(stella / "pb4404_map.db").value();
  EXPECT_EQ(map.keyframes.size(), 12u);
  EXPECT_EQ(map.landmarks.size(), 3136u);
  // The database's figures: 8,410 observations reprojecting with a median of
  // 0.55 px (pinhole of the database's camera, no distortion: undistorted keypoints).
  CameraModel camera =
      CameraModel::FromHfov(640, 480, 60.0);  // fx = fy = 554.26, as in its cameras table
  std::map<long long, Eigen::Vector3d> xyz;
  for (const StellaLandmark& l : map.landmarks) xyz[l.id] = l.xyz;
  std::vector<double> errors;
  for (const StellaKeyframe& k : map.keyframes) {
    for (size_t i = 0; i < k.keypoints_px.size(); ++i) {
      if (k.landmark[i] < 0 || !xyz.count(k.landmark[i])) continue;
      const Eigen::Vector3d c = k.cam_from_world * xyz[k.landmark[i]];
      const Eigen::Vector2d px(camera.fx * c.x() / c.z() + camera.cx,
                               camera.fy * c.y() / c.z() + camera.cy);
      errors.push_back((px - k.keypoints_px[i]).norm());
    }
  }
  EXPECT_EQ(errors.size(), 8410u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_NEAR(errors[errors.size() / 2], 0.55, 0.05);
  // Through the import: 372 frames at 5 Hz, the map from image 7 on.
  const fs::path dir = testing::TempDir("vo_import_stella_real");
  fs::copy(stella / "frame_trajectory.txt", dir / "frame_trajectory.txt");
  fs::copy(stella / "pb4404_map.db", dir / "pb4404_map.db");
  std::vector<FrameRecord> frames;
  for (int i = 0; i < 372; ++i) frames.push_back({i, i / 5.0, "images/x.png"});
  const VoResult r = ImportVisualOdometry(dir, camera, frames).value();
  EXPECT_EQ(r.system, "stella_vslam");
  EXPECT_FALSE(r.frames[6].has_pose());
  EXPECT_EQ(r.frames[6].status, FrameStatus::kNotInitialized);
  EXPECT_TRUE(r.frames[7].has_pose());
  int keyframes = 0;
  size_t observations = 0;
  for (const FrameResult& f : r.frames) {
    keyframes += f.keyframe;
    observations += f.observations.size();
  }
  EXPECT_EQ(keyframes, 12);
  EXPECT_EQ(observations, 8410u);
}

}  // namespace
}  // namespace trisense::core
