#pragma once
// The fusion's stages in order (DESIGN.md section 4), each a function of the
// run: vo, gpr_events, image_edges, correspondence (with virtual_poses),
// scale, optimize (sync, eq. (10), re-sync), georef, plausibility. A stage
// returns an error for bad input; otherwise its outcome: the fusion goes on,
// or it stops with a reason (a result, not an error).

#include <optional>
#include <span>
#include <string>
#include <utility>

#include "core/fusion/fusion_run.h"
#include "core/io/status.h"

namespace trisense::core {

class StageOutcome {
 public:
  static StageOutcome GoOn() { return StageOutcome(); }
  static StageOutcome Stop(std::string reason) {
    StageOutcome o;
    o.stop_reason_ = std::move(reason);
    return o;
  }
  bool goes_on() const { return !stop_reason_.has_value(); }
  const std::string& stop_reason() const { return *stop_reason_; }

 private:
  std::optional<std::string> stop_reason_;
};

using StageFn = Expected<StageOutcome> (*)(FusionRun&);

// The sensor stages, one file each (vo_stage.cc, ...).
Expected<StageOutcome> VoStage(FusionRun& r);          // the camera track and the map
Expected<StageOutcome> GprEventsStage(FusionRun& r);   // the plates' bars in the radargram
Expected<StageOutcome> ImageEdgesStage(FusionRun& r);  // the plate map from the images
// The fusion stages, one file each (correspondence_stage.cc, ...).
Expected<StageOutcome> CorrespondenceStage(FusionRun& r);  // virtual poses and the TSSMs
Expected<StageOutcome> ScaleStage(FusionRun& r);           // eq. (2), the local scales
Expected<StageOutcome> OptimizeStage(FusionRun& r);        // sync, eq. (10), re-sync
Expected<StageOutcome> GeorefStage(FusionRun& r);          // every scan's pose, the fused files
Expected<StageOutcome> PlausibilityStage(FusionRun& r);    // the fused track against the encoder

struct FusionStage {
  const char* name;
  StageFn run;
};
// The stages, in order.
std::span<const FusionStage> FusionStages();

// The inputs other than the images (calib.yaml, frames.csv, rig.yaml, the
// DZT) and the run's provenance.
Status ReadInputs(FusionRun& r);

}  // namespace trisense::core
