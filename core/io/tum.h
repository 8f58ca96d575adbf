#pragma once
// TUM trajectory files: one line per pose, "t tx ty tz qx qy qz qw", the pose
// being world_from_sensor (Hamilton quaternion).

#include <filesystem>
#include <string>
#include <vector>

#include "core/geometry/rigid3.h"
#include "core/io/status.h"

namespace trisense::core {

struct StampedPose {
  double t_s = 0.0;
  Rigid3d world_from_sensor;
};

std::string FormatTum(const std::vector<StampedPose>& poses);
Status WriteTum(const std::filesystem::path& path, const std::vector<StampedPose>& poses);
Expected<std::vector<StampedPose>> ReadTum(const std::filesystem::path& path);
// The same from text; `path` labels errors.
Expected<std::vector<StampedPose>> ParseTum(const std::string& text,
                                            const std::filesystem::path& path);

}  // namespace trisense::core
