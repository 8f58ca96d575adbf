#pragma once
// Options of `trisense fuse`: the visual odometry, the stages of the paper's
// fusion, and the switches a study varies. Read from a YAML file
// (`--config`) where every key is optional and unknown keys are errors.

#include <filesystem>
#include <string>

#include "core/io/status.h"
#include "core/optimize/fusion_optimizer.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

struct FusionOptions {
  VoOptions vo;
  std::string vo_import;        // folder with an external SLAM result; empty: run trisense's VO
  bool use_plate_size = false;  // the catalogue's nominal plate size as a metric constraint
  Eq10Options eq10;             // the penalised optimisation and its continuation
  int max_resync_rounds = 3;    // re-sync and re-optimise at most this many times
  int observations_per_frame =
      40;  // reprojections a non-keyframe brings to C (keyframes bring all)
  double resync_tolerance_scans = 0.1;  // stop when no frame's scan moves more than this
};

// Reads a fusion config; the error names the file, line and key.
Expected<FusionOptions> ReadFusionOptions(const std::filesystem::path& path);

}  // namespace trisense::core
