#include "core/fusion/stages.h"

#include "core/io/content_hash.h"
#include "trisense_version.h"

namespace trisense::core {

namespace {

const FusionStage kStages[] = {{"vo", VoStage},
                               {"gpr_events", GprEventsStage},
                               {"image_edges", ImageEdgesStage},
                               {"correspondence", CorrespondenceStage},
                               {"scale", ScaleStage},
                               {"optimize", OptimizeStage},
                               {"georef", GeorefStage},
                               {"plausibility", PlausibilityStage}};

}  // namespace

std::span<const FusionStage> FusionStages() { return kStages; }

// The inputs other than the images, and the run's provenance.
Status ReadInputs(FusionRun& r) {
  Expected<CameraModel> camera = ReadCalib(r.dataset / "camera" / "calib.yaml");
  if (!camera.ok()) return camera.status();
  r.s.camera = *camera;
  Expected<std::vector<FrameRecord>> frames = ReadFrames(r.dataset / "camera" / "frames.csv");
  if (!frames.ok()) return frames.status();
  r.frames = std::move(*frames);
  Expected<Rig> rig = ReadRig(r.dataset / "rig.yaml");
  if (!rig.ok()) return rig.status();
  r.s.rig = *rig;
  Expected<DztFile> dzt = ReadDzt(r.dataset / "gpr" / "line.dzt");
  if (!dzt.ok()) return dzt.status();
  r.dzt = std::move(*dzt);
  r.scans_per_m = r.dzt.headers[0].rhf_spm;
  // What this fusion came from: evaluate checks it against the truth.
  Expected<std::string> dataset_hash = DatasetHash(r.dataset, r.held_images);
  if (!dataset_hash.ok()) return dataset_hash.status();
  r.report["provenance"] = {{"dataset_hash", *dataset_hash},
                            {"vo_import", r.options.vo_import},
                            {"version", TRISENSE_VERSION}};
  if (r.dzt.partial_scan_bytes > 0)
    Warn(r, "gpr/line.dzt: the last scan is cut short (" +
                std::to_string(r.dzt.partial_scan_bytes) + " bytes); its " +
                std::to_string(r.dzt.scans()) + " whole scans are used");
  return Status::Ok();
}

}  // namespace trisense::core
