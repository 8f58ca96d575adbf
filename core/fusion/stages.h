#pragma once
// The fusion's stages in order (DESIGN.md section 4), each a function of the
// run: vo, gpr_events, image_edges, correspondence (with virtual_poses),
// scale, optimize (sync, eq. (10), re-sync), georef. A stage returns an error
// for bad input; otherwise the reason the fusion cannot go on, empty when it
// can.

#include <span>
#include <string>

#include "core/fusion/fusion_run.h"
#include "core/io/status.h"

namespace trisense::core {

using StageFn = Expected<std::string> (*)(FusionRun&);

// The sensor stages (sensor_stages.cc).
Expected<std::string> VoStage(FusionRun& r);          // the camera track and the map
Expected<std::string> GprEventsStage(FusionRun& r);   // the plates' bars in the radargram
Expected<std::string> ImageEdgesStage(FusionRun& r);  // the plate map from the images
// The fusion stages (fusion_stages.cc).
Expected<std::string> CorrespondenceStage(FusionRun& r);  // virtual poses and the TSSMs
Expected<std::string> ScaleStage(FusionRun& r);           // eq. (2), the local scales
Expected<std::string> OptimizeStage(FusionRun& r);        // sync, eq. (10), re-sync
Expected<std::string> GeorefStage(FusionRun& r);          // every scan's pose, the fused files
Expected<std::string> PlausibilityStage(FusionRun& r);    // the fused track against the encoder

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
