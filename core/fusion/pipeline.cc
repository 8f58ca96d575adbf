#include "core/fusion/pipeline.h"

#include <nlohmann/json.hpp>

#include "core/io/camera_dataset.h"
#include "core/io/file_util.h"
#include "core/vo/vo_dataset.h"
#include "core/vo/vo_import.h"

namespace trisense::core {

namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json VoJson(const VoStats& s, bool imported) {
  nlohmann::ordered_json lost = nlohmann::ordered_json::array();
  for (const auto& [a, b] : s.lost_spans) lost.push_back({a, b});
  return {{"source", imported ? "import" : "trisense"},
          {"frames", s.frames},
          {"frames_tracked", s.tracked},
          {"keyframes", s.keyframes},
          {"points", s.points},
          {"initializations", s.initializations},
          {"relocalizations", s.relocalizations},
          {"place_recognitions", s.place_recognitions},
          {"lost_spans", lost},
          {"extract_s", s.extract_s},
          {"track_s", s.track_s},
          {"mapping_s", s.mapping_s},
          {"global_ba_s", s.global_ba_s},
          {"wall_s", s.wall_s}};
}

}  // namespace

Expected<FusionSummary> Fuse(const fs::path& dataset, const fs::path& out_dir, const FusionOptions& options,
                             const StageProgressFn& progress) {
  Expected<StagedDir> fused = StagedDir::Create(out_dir / "fused");
  if (!fused.ok()) return fused.status();
  FusionSummary summary;
  Expected<VoResult> vo = Status::Error("unset");
  if (options.vo_import.empty()) {
    vo = RunVisualOdometry(dataset, options.vo, [&](size_t done, size_t total) {
      if (progress) progress("vo", done, total);
    });
  } else {
    Expected<CameraModel> camera = ReadCalib(dataset / "camera" / "calib.yaml");
    if (!camera.ok()) return camera.status();
    Expected<std::vector<FrameRecord>> frames = ReadFrames(dataset / "camera" / "frames.csv");
    if (!frames.ok()) return frames.status();
    vo = ImportVisualOdometry(options.vo_import, *camera, *frames);
  }
  if (!vo.ok()) return vo.status();
  summary.vo = vo->stats;
  TS_RETURN_IF_ERROR(WriteVoTrajectory(fused->path() / "vo_trajectory.tum", *vo));
  TS_RETURN_IF_ERROR(WriteVoFrames(fused->path() / "vo_frames.csv", *vo));
  nlohmann::ordered_json report;
  report["vo"] = VoJson(vo->stats, !options.vo_import.empty());
  summary.ok = vo->stats.tracked >= 2;
  if (!summary.ok) summary.reason = "visual odometry tracked fewer than two frames";
  report["status"] = summary.ok ? "ok" : "failed";
  if (!summary.ok) report["reason"] = summary.reason;
  TS_RETURN_IF_ERROR(WriteTextFile(fused->path() / "fusion.json", report.dump(2) + "\n"));
  TS_RETURN_IF_ERROR(fused->Commit());
  return summary;
}

}  // namespace trisense::core
