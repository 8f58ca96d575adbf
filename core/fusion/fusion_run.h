#pragma once
// What the fusion's stages share: the state they pass on, one run's inputs
// and report, and the helpers that keep the state consistent and write it to
// fusion.json. Callers of Fuse see it through AfterStageFn (pipeline.h),
// between two stages; it lives as long as the Fuse call.

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "core/correspondence/correspondence.h"
#include "core/fusion/fusion_options.h"
#include "core/fusion/pipeline.h"
#include "core/gpr_events/gpr_events.h"
#include "core/image_edges/plate_edges.h"
#include "core/io/camera_dataset.h"
#include "core/io/dzt.h"
#include "core/io/rig.h"
#include "core/optimize/fusion_optimizer.h"
#include "core/sync/sync.h"
#include "core/virtual_poses/virtual_poses.h"
#include "core/vo/visual_odometry.h"

namespace trisense::core {

using json = nlohmann::ordered_json;

// The plate edges' scale scatter (PlateSizeScaleSigma).
struct PlateScaleSpread {
  int edges = 0;
  double effective_edges = 0.0;
  double sigma = -1.0;  // relative; negative with fewer than two edges
};

// Everything the stages pass on to each other: the one state of the pipeline.
struct State {
  CameraModel camera;
  Rig rig;
  VoResult vo;
  CameraTrack track;
  std::vector<int> track_of_frame;  // -1 where the frame has no pose
  std::vector<Eigen::Vector3d> points;
  std::vector<int> anchor;  // first track index that sees each point
  std::vector<TrackObservation> observations;
  PlateMap plates;
  std::vector<Tssm> tssms;
  double metres_per_unit = 1.0;
  GprEvents events;
  // The plates in each frame's image (by frames.csv position), detected
  // while the VO stage had it read (`detected`); image_edges keeps those of
  // the posed frames. `detect_s`: the detection's time, image_edges' share.
  std::vector<std::vector<PlateSighting>> sightings;
  bool detected = false;
  double detect_s = 0.0;
  std::vector<Crossing> crossings;
  FrameSync sync;
  std::vector<double> turn_m;  // encoder travel in turns between TSSMs p-1, p (TravelInTurns)
  std::vector<Eigen::Vector3d> pattern_xyz;
  std::vector<TrackObservation> pattern_obs;
  std::vector<PatternDistance> pattern_distances;
  PlateScaleSpread plate_scale;  // how well the plate edges fix the metre
  double kappa = 1.0;
  bool g_measured = false;  // eq. (10) weighed G by the encoder's noise
};

// One fusion run: its inputs, the state the stages pass on, and what it
// reports. Each stage reads and writes its fields as DESIGN.md section 4's
// table names them.
struct FusionRun {
  FusionRun(std::filesystem::path dataset_dir, const FusionOptions& fusion_options,
            const StageProgressFn& progress_fn, std::filesystem::path fused_dir)
      : dataset(std::move(dataset_dir)),
        options(fusion_options),
        progress(progress_fn),
        fused(std::move(fused_dir)) {}
  // Inputs.
  std::filesystem::path dataset;
  const FusionOptions& options;
  const StageProgressFn& progress;
  std::filesystem::path fused;              // the staged fused/ folder
  const HeldImages* held_images = nullptr;  // images read from memory, not from their files
  std::vector<FrameRecord> frames;
  DztFile dzt;
  double scans_per_m = 0.0;
  // Passed on, stage to stage.
  State s;
  // Reported (fusion.json).
  FusionSummary summary;
  json report, stages, warnings = json::array();
};

// The poses of the frames with one (`has` marks them), by frame index.
std::vector<Rigid3d> FramePoses(const State& s, std::vector<char>* has);
// After the poses change: the plates' points again, and each TSSM's crossing
// found again (same plate edge, same direction, nearest in time).
void Refresh(State& s, double max_shift_s);
// The TSSMs at the paper's global scale (one scale from the first plate to
// the last, Table I's comparison) instead of the local scales, from the
// run's state after correspondence; the run itself is left as it is.
std::vector<Tssm> GlobalScaleTssms(const FusionRun& r);
// The plates' pattern for the plate-size constraint: each edge's colour
// changes lie a whole number of checker cells from its first corner.
void PatternConstraints(const State& s, std::vector<Eigen::Vector3d>* xyz,
                        std::vector<TrackObservation>* obs,
                        std::vector<PatternDistance>* distances);

// With the plate size, how well the camera's plate distances fix the metre,
// from the VO map before eq. (10) fits the points to them: each plate edge's
// own scale (its summed point distances over its summed nominal distances;
// the distances on one edge share its points, so an edge is one measurement),
// their scatter weighted by the edges' nominal lengths, over the square root
// of the edges' effective number (Kish). The scatter holds the points'
// localisation and the VO's scale drift between the plates, not a bias
// common to every edge.
PlateScaleSpread PlateSizeScaleSigma(const std::vector<Eigen::Vector3d>& xyz,
                                     const std::vector<PatternDistance>& distances);

// A warning for fusion.json and the summary.
void Warn(FusionRun& r, const std::string& warning);
double Since(std::chrono::steady_clock::time_point t);

// fusion.json's parts.
json ImportJson(const VoResult& vo);
json VoJson(const VoStats& s, bool imported);
json TssmJson(const std::vector<Tssm>& tssms);
json StepJson(const ContinuationStep& st, bool stalled);

}  // namespace trisense::core
