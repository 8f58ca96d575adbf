#pragma once
// External-SLAM import folders (core/vo/vo_import.h) made from trisense's own
// visual odometry, as another system would write them: every frame's pose or
// a gap, observations for keyframes only, or no map at all.

#include <filesystem>
#include <string>

#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"
#include "core/vo/visual_odometry.h"

namespace trisense::testing {

struct ImportShape {
  bool map = true;                   // points.csv and observations.csv
  int observation_stride = 1;        // observations of every Nth frame only (keyframe SLAM: 5)
  int first_frame = 0;               // poses from this frame on (a late start)
  int gap_begin = -1, gap_end = -1;  // frames [gap_begin, gap_end) without a pose
};

inline void WriteImport(const core::VoResult& vo, const ImportShape& shape,
                        const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<core::StampedPose> poses;
  core::CsvWriter obs({"frame", "point", "u_px", "v_px"});
  for (size_t f = 0; f < vo.frames.size(); ++f) {
    const core::FrameResult& fr = vo.frames[f];
    const int i = static_cast<int>(f);
    if (!fr.has_pose() || i < shape.first_frame || (i >= shape.gap_begin && i < shape.gap_end))
      continue;
    poses.push_back({fr.t_s, fr.cam_from_world.Inverse()});
    if (!shape.map || i % shape.observation_stride != 0) continue;
    for (const core::FrameObservation& o : fr.observations) {
      if (!vo.points[o.point].allFinite()) continue;
      const Eigen::Vector2d px = vo.camera.NormalizedToPixel(o.normalized);
      obs.Add(i).Add(o.point).Add(px.x()).Add(px.y());
      obs.EndRow();
    }
  }
  EXPECT_TRUE(core::WriteTum(dir / "trajectory.tum", poses).ok());
  if (!shape.map) return;
  core::CsvWriter points({"id", "x", "y", "z"});
  for (size_t p = 0; p < vo.points.size(); ++p) {
    if (!vo.points[p].allFinite()) continue;
    points.Add(p).Add(vo.points[p].x()).Add(vo.points[p].y()).Add(vo.points[p].z());
    points.EndRow();
  }
  EXPECT_TRUE(core::WriteTextFile(dir / "points.csv", points.text()).ok());
  EXPECT_TRUE(core::WriteTextFile(dir / "observations.csv", obs.text()).ok());
}

}  // namespace trisense::testing
