#include "core/fusion/pipeline.h"

#include <chrono>

#include "core/fusion/stages.h"
#include "core/io/file_util.h"

namespace trisense::core {

namespace fs = std::filesystem;

Expected<FusionSummary> Fuse(const fs::path& dataset, const fs::path& out_dir,
                             const FusionOptions& options, const StageProgressFn& progress,
                             const AfterStageFn& after_stage, const HeldImages* held) {
  const auto start = std::chrono::steady_clock::now();
  TS_RETURN_IF_ERROR(options.Check());
  Expected<StagedDir> fused = StagedDir::Create(out_dir / "fused");
  if (!fused.ok()) return fused.status();
  // The configuration this run used, every key resolved.
  TS_RETURN_IF_ERROR(
      WriteTextFile(fused->path() / "fusion_config.yaml", FormatFusionOptions(options)));
  FusionRun r(dataset, options, progress, fused->path());
  r.held_images = held;
  TS_RETURN_IF_ERROR(ReadInputs(r));
  // The stages in turn, until one cannot go on: that stage and its reason
  // are the result (a failed fusion still writes what it has).
  std::string failed_stage, reason;
  FusionSummary& summary = r.summary;
  for (const FusionStage& stage : FusionStages()) {
    Expected<StageOutcome> outcome = stage.run(r);
    if (!outcome.ok()) return outcome.status();
    if (!outcome->goes_on()) {
      failed_stage = stage.name;
      reason = outcome->stop_reason();
      break;
    }
    if (after_stage && !after_stage(stage.name, r)) {
      summary.stopped_after = stage.name;
      reason = std::string("stopped after ") + stage.name;
      break;
    }
  }
  summary.ok = reason.empty();
  summary.reason = reason;
  for (const json& w : r.warnings) summary.warnings.push_back(w.get<std::string>());
  summary.tssms = static_cast<int>(r.s.tssms.size());
  summary.wall_s = Since(start);
  r.report["status"] = summary.ok ? "ok" : !summary.stopped_after.empty() ? "stopped" : "failed";
  if (!summary.stopped_after.empty()) r.report["stopped_after"] = summary.stopped_after;
  if (!summary.ok) r.report["reason"] = reason;
  if (!failed_stage.empty()) r.report["failed_stage"] = failed_stage;
  r.report["stages"] = r.stages;
  r.report["warnings"] = r.warnings;
  r.report["wall_s"] = summary.wall_s;
  TS_RETURN_IF_ERROR(WriteTextFile(fused->path() / "fusion.json", r.report.dump(2) + "\n"));
  TS_RETURN_IF_ERROR(fused->Commit());
  return summary;
}

}  // namespace trisense::core
