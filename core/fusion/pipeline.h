#pragma once
// `trisense fuse`: from a dataset folder (camera images, DZT, rig.yaml; no
// truth anywhere) to the metric reconstruction in DIR/fused, stage by stage
// as DESIGN.md section 4 lists them: vo, gpr_events, image_edges,
// virtual_poses, correspondence, scale, sync, optimize (with re-sync), georef.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/fusion/fusion_options.h"
#include "core/io/status.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

using StageProgressFn = std::function<void(const std::string& stage, size_t done, size_t total)>;

struct FusionSummary {
  bool ok = false;
  std::string reason;  // why the fusion failed, when !ok (a result, not a crash)
  VoStats vo;
  int tssms = 0;               // matched three-sensor synchronisation moments
  double encoder_scale = 1.0;  // kappa: encoder distance / true distance (1 unless estimated)
  double wall_s = 0.0;
  std::vector<std::string> warnings;  // also in fusion.json: what a user should know
};

// Runs the fusion on `dataset` and writes `out_dir`/fused. Bad input (a
// missing or malformed file) is an error; a fusion that cannot reach a
// result returns ok = false with the reason, and writes what it has.
Expected<FusionSummary> Fuse(const std::filesystem::path& dataset,
                             const std::filesystem::path& out_dir, const FusionOptions& options,
                             const StageProgressFn& progress = {});

}  // namespace trisense::core
