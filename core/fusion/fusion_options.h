#pragma once
// Options of `trisense fuse`: the visual odometry, the stages of the paper's
// fusion, and the switches a study varies. Read from a YAML file
// (`--config`) where every key is optional and unknown keys are errors.

#include <filesystem>
#include <string>

#include "core/io/status.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

struct FusionOptions {
  VoOptions vo;
  std::string vo_import;        // folder with an external SLAM result; empty: run trisense's VO
  bool use_plate_size = false;  // the catalogue's nominal plate size as a metric constraint
};

// Reads a fusion config; the error names the file, line and key.
Expected<FusionOptions> ReadFusionOptions(const std::filesystem::path& path);

}  // namespace trisense::core
