#pragma once
// `trisense fuse`: from a dataset folder (camera images, DZT, rig.yaml; no
// truth anywhere) to the metric reconstruction in DIR/fused, stage by stage
// (core/fusion/stages.h lists them: DESIGN.md section 4's, with virtual
// poses inside correspondence and the sync inside optimize, then the
// plausibility check of the fused track against the encoder).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/fusion/fusion_options.h"
#include "core/io/held_images.h"
#include "core/io/status.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

using StageProgressFn = std::function<void(const std::string& stage, size_t done, size_t total)>;

struct FusionRun;
// Called after each stage that went on, with the run so far (its typed
// state, core/fusion/fusion_run.h): a study, a test or a tuner reads or
// changes the state there, or records a variant in the run's report;
// returning false stops the fusion after that stage (fusion.json says
// "stopped" and which stage, and the folder holds what the run had).
using AfterStageFn = std::function<bool(const char* stage, FusionRun& run)>;

struct FusionSummary {
  bool ok = false;
  std::string reason;         // why the fusion failed, when !ok (a result, not a crash)
  std::string stopped_after;  // the stage after which AfterStageFn stopped it (then !ok)
  VoStats vo;
  int tssms = 0;               // matched three-sensor synchronisation moments
  double encoder_scale = 1.0;  // kappa: encoder distance / true distance (1 unless estimated)
  double wall_s = 0.0;
  std::vector<std::string> warnings;  // also in fusion.json: what a user should know
};

// Runs the fusion on `dataset` and writes `out_dir`/fused. Bad input (a
// missing or malformed file) is an error; a fusion that cannot reach a
// result returns ok = false with the reason, and writes what it has. The
// camera images in `held` are taken from memory instead of their files.
Expected<FusionSummary> Fuse(const std::filesystem::path& dataset,
                             const std::filesystem::path& out_dir, const FusionOptions& options,
                             const StageProgressFn& progress = {},
                             const AfterStageFn& after_stage = {},
                             const HeldImages* held = nullptr);

}  // namespace trisense::core
