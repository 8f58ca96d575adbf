#pragma once
// The camera part of a dataset: camera/calib.yaml (flat keys width height fx
// fy cx cy k1 k2 p1 p2 fps) and camera/frames.csv (index,t_s,file; file is
// relative to the camera/ folder; t_s is the camera's own clock).

#include <filesystem>
#include <string>
#include <vector>

#include "core/geometry/camera_model.h"
#include "core/io/status.h"

namespace trisense::core {

struct FrameRecord {
  int index = 0;
  double t_s = 0.0;
  std::string file;  // relative to dataset/camera/
};

std::string FormatCalib(const CameraModel& camera);
Expected<CameraModel> ReadCalib(const std::filesystem::path& path);

std::string FormatFrames(const std::vector<FrameRecord>& frames);
Expected<std::vector<FrameRecord>> ReadFrames(const std::filesystem::path& path);

}  // namespace trisense::core
