#pragma once
// stella_vslam's map database (saved with `-o map.db` and `map_format:
// sqlite3`): its keyframes with their poses and undistorted keypoints, the
// landmarks, and which landmark each keypoint sees. Tables and columns as
// stella_vslam 0.6 writes them (src/stella_vslam/io/map_database_io_sqlite3.cc
// and data/{keyframe,landmark}.cc there; ../shared/data/stella/README.md):
//   keyframes(id, ts, pose_cw, n_keypts, undist_keypts)
//     pose_cw: 16 float64, T_cam_from_world, column-major
//     undist_keypts: n_keypts x 28 bytes, OpenCV KeyPoint (x, y, size, angle,
//       response float32; octave, class_id int32), undistorted pixels
//   landmarks(id, pos_w)        pos_w: 3 float64, world frame
//   associations(id, lm_ids)    id = keyframe id; lm_ids: n_keypts int32, -1 for none
// All blobs little-endian.

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"
#include "core/io/status.h"

namespace trisense::core {

struct StellaKeyframe {
  long long id = 0;
  double t_s = 0.0;
  Rigid3d cam_from_world;
  std::vector<Eigen::Vector2d> keypoints_px;  // undistorted pixels
  std::vector<long long> landmark;            // per keypoint, -1 for none
};

struct StellaLandmark {
  long long id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
};

struct StellaMap {
  std::vector<StellaKeyframe> keyframes;  // by id
  std::vector<StellaLandmark> landmarks;  // by id
};

// Reads the map; an error names the file and the table or row at fault.
Expected<StellaMap> ReadStellaMap(const std::filesystem::path& path);

}  // namespace trisense::core
