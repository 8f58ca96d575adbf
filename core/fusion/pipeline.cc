#include "core/fusion/pipeline.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/correspondence/correspondence.h"
#include "core/fusion/fused_outputs.h"
#include "core/georef/georef.h"
#include "core/gpr/display_chain.h"
#include "core/gpr_events/gpr_events.h"
#include "core/image_edges/plate_edges.h"
#include "core/io/camera_dataset.h"
#include "core/io/content_hash.h"
#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/file_util.h"
#include "core/io/rig.h"
#include "core/optimize/fusion_optimizer.h"
#include "core/scale/local_scale.h"
#include "core/sync/sync.h"
#include "core/vo/pose_triangulation.h"
#include "core/vo/vo_dataset.h"
#include "core/vo/vo_import.h"
#include "trisense_version.h"

namespace trisense::core {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// Fewer map points than this and the deck plane is fitted to points
// triangulated from the images with the poses instead.
constexpr size_t kMinDeckPoints = 50;
// The camera's plate-edge localisation, 1 sigma (the uncertainty's model).
constexpr double kEdgeSigmaPx = 0.5;
// The plate size fixes the scale no better than this (relative).
constexpr double kMinScaleSigma = 1e-4;

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// What an external SLAM import brought: the fusion's inputs from it.
json ImportJson(const VoResult& vo) {
  int posed = 0, observed = 0, first = -1;
  size_t observations = 0;
  for (size_t f = 0; f < vo.frames.size(); ++f) {
    posed += vo.frames[f].has_pose();
    if (first < 0 && vo.frames[f].has_pose()) first = static_cast<int>(f);
    observed += !vo.frames[f].observations.empty();
    observations += vo.frames[f].observations.size();
  }
  return {{"system", vo.system},
          {"frames_posed", posed},
          {"frames_with_observations", observed},
          {"observations", observations},
          {"map_points", vo.points.size()},
          {"first_posed_frame", first}};
}

json VoJson(const VoStats& s, bool imported) {
  json lost = json::array();
  for (const auto& [a, b] : s.lost_spans) lost.push_back({a, b});
  return {{"source", imported ? "import" : "trisense"},
          {"frames", s.frames},
          {"frames_tracked", s.tracked},
          // What an import does not say is unknown, not zero.
          {"keyframes", imported ? json(nullptr) : json(s.keyframes)},
          {"points", s.points},
          {"initializations", imported ? json(nullptr) : json(s.initializations)},
          {"relocalizations", imported ? json(nullptr) : json(s.relocalizations)},
          {"place_recognitions", imported ? json(nullptr) : json(s.place_recognitions)},
          {"lost_spans", lost},
          {"extract_s", s.extract_s},
          {"track_s", s.track_s},
          {"mapping_s", s.mapping_s},
          {"global_ba_s", s.global_ba_s},
          {"wall_s", s.wall_s}};
}

json TssmJson(const std::vector<Tssm>& tssms) {
  json out = json::array();
  for (const Tssm& t : tssms) {
    out.push_back({{"p", t.p},
                   {"l_m", t.l_m},
                   {"scan", t.scan},
                   {"t_s", t.crossing.t_s},
                   {"plate", t.crossing.plate},
                   {"edge", t.crossing.plate * 4 + t.crossing.side},
                   {"entering", t.crossing.entering},
                   {"gpr_m", {t.crossing.gpr.x(), t.crossing.gpr.y(), t.crossing.gpr.z()}}});
  }
  return out;
}

// One solve of eq. (10), as fusion.json reports it.
json StepJson(const Eq10Step& st, bool stalled) {
  return {{"alpha", st.alpha},
          {"beta", st.beta},
          {"iterations", st.iterations},
          {"relative_terms", st.relative_terms},
          {"initial_cost", st.initial_cost},
          {"final_cost", st.final_cost},
          {"max_g", st.max_g},
          {"rms_f", st.rms_f},
          {"kappa", st.kappa},
          {"seconds", st.seconds},
          {"termination", st.termination},
          {"stalled", stalled}};
}

// Everything the stages pass on to each other.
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
};

std::vector<Rigid3d> FramePoses(const State& s, std::vector<char>* has) {
  std::vector<Rigid3d> poses(s.track_of_frame.size());
  has->assign(s.track_of_frame.size(), 0);
  for (size_t f = 0; f < s.track_of_frame.size(); ++f) {
    if (s.track_of_frame[f] >= 0) {
      poses[f] = s.track.cam_from_world[s.track_of_frame[f]];
      (*has)[f] = 1;
    }
  }
  return poses;
}

// After the poses change: the plates' points again, and each TSSM's crossing
// found again (same plate edge, same direction, nearest in time).
void Refresh(State& s) {
  std::vector<char> has;
  TriangulatePlates(s.plates, FramePoses(s, &has));
  const std::vector<Crossing> crossings =
      FindCrossings(s.plates, s.track, s.rig.cam_from_gpr, s.metres_per_unit);
  for (Tssm& t : s.tssms) {
    const Crossing* best = nullptr;
    for (const Crossing& c : crossings) {
      if (c.plate != t.crossing.plate || c.side != t.crossing.side ||
          c.entering != t.crossing.entering)
        continue;
      if (!best || std::abs(c.t_s - t.crossing.t_s) < std::abs(best->t_s - t.crossing.t_s))
        best = &c;
    }
    if (best && std::abs(best->t_s - t.crossing.t_s) < 1.0) t.crossing = *best;
  }
}

// The plates' pattern for the plate-size constraint: each edge's colour
// changes lie a whole number of checker cells from its first corner.
void PatternConstraints(const State& s, std::vector<Eigen::Vector3d>* xyz,
                        std::vector<TrackObservation>* obs,
                        std::vector<PatternDistance>* distances) {
  const double cell = s.rig.landmarks.checker_cell_m;
  std::vector<int> slot(s.plates.points.size(), -1);
  for (const PlateEdges& plate : s.plates.plates) {
    for (int side = 0; side < 4; ++side) {
      const EdgePoint& corner = s.plates.points[plate.corner_point[side]];
      const EdgeLine& edge = plate.edges[side];
      if (!edge.valid || !corner.valid) continue;
      std::vector<std::pair<int, int>> on_edge;  // (cell index, point)
      for (size_t i = 0; i < s.plates.points.size(); ++i) {
        const EdgePoint& p = s.plates.points[i];
        if (p.plate != plate.id || p.side != side || !p.valid) continue;
        const int index =
            static_cast<int>(std::lround(edge.direction.dot(p.xyz - corner.xyz) / cell));
        if (index <= 0) continue;
        if (slot[i] < 0) {
          slot[i] = static_cast<int>(xyz->size());
          xyz->push_back(p.xyz);
          for (size_t v = 0; v < p.frames.size(); ++v) {
            const int k = s.track_of_frame[p.frames[v]];
            if (k >= 0) obs->push_back({k, slot[i], p.normalized[v], 1.0});
          }
        }
        on_edge.push_back({index, slot[i]});
      }
      for (size_t a = 0; a < on_edge.size(); ++a) {
        for (size_t b = a + 1; b < on_edge.size(); ++b) {
          const int cells = std::abs(on_edge[a].first - on_edge[b].first);
          if (cells > 0) distances->push_back({on_edge[a].second, on_edge[b].second, cells * cell});
        }
      }
    }
  }
}

// One fusion run: its inputs, the state the stages pass on, and what it
// reports. Each stage reads and writes its fields as DESIGN.md section 4's
// table names them.
struct Run {
  Run(fs::path dataset_dir, const FusionOptions& fusion_options, const StageProgressFn& progress_fn,
      fs::path fused_dir)
      : dataset(std::move(dataset_dir)),
        options(fusion_options),
        progress(progress_fn),
        fused(std::move(fused_dir)) {}
  // Inputs.
  fs::path dataset;
  const FusionOptions& options;
  const StageProgressFn& progress;
  fs::path fused;  // the staged fused/ folder
  std::vector<FrameRecord> frames;
  DztFile dzt;
  double scans_per_m = 0.0;
  // Passed on.
  State s;
  GprEvents events;
  std::vector<Crossing> crossings;
  FrameSync sync;
  std::vector<Eigen::Vector3d> pattern_xyz;
  std::vector<TrackObservation> pattern_obs;
  std::vector<PatternDistance> pattern_distances;
  double kappa = 1.0;
  // Reported (fusion.json).
  FusionSummary summary;
  json report, stages, warnings = json::array();
};

// A stage: an error for bad input; otherwise the reason the fusion cannot go
// on, empty when it can.
using StageFn = Expected<std::string> (*)(Run&);

void Warn(Run& r, const std::string& warning) { r.warnings.push_back(warning); }

// vo: the camera track C and the map points, from our VO or an import.
Expected<std::string> VoStage(Run& r) {
  const auto t0 = std::chrono::steady_clock::now();
  State& s = r.s;
  const FusionOptions& options = r.options;
  Expected<VoResult> vo = options.vo_import.empty()
                              ? RunVisualOdometry(r.dataset, options.vo,
                                                  [&](size_t d, size_t n) {
                                                    if (r.progress) r.progress("vo", d, n);
                                                  })
                              : ImportVisualOdometry(options.vo_import, s.camera, r.frames);
  if (!vo.ok()) return vo.status();
  s.vo = std::move(*vo);
  r.summary.vo = s.vo.stats;
  r.report["vo"] = VoJson(s.vo.stats, !options.vo_import.empty());
  if (!options.vo_import.empty()) {
    r.report["vo"]["import"] = ImportJson(s.vo);
    const json& in = r.report["vo"]["import"];
    if (in["map_points"] == 0)
      Warn(r,
           "the import has no map (trajectory only): eq. (10) has no reprojections "
           "and holds the frames by their imported relative poses");
    else if (in["frames_with_observations"].get<int>() < in["frames_posed"].get<int>())
      Warn(r, "the import has observations in " +
                  std::to_string(in["frames_with_observations"].get<int>()) + " of " +
                  std::to_string(in["frames_posed"].get<int>()) +
                  " posed frames (keyframes only?): the others are held by their "
                  "imported relative poses");
  }
  r.stages["vo"] = {{"wall_s", Since(t0)}};
  TS_RETURN_IF_ERROR(WriteVoTrajectory(r.fused / "vo_trajectory.tum", s.vo));
  TS_RETURN_IF_ERROR(WriteVoFrames(r.fused / "vo_frames.csv", s.vo));
  s.track_of_frame.assign(s.vo.frames.size(), -1);
  for (size_t f = 0; f < s.vo.frames.size(); ++f) {
    if (!s.vo.frames[f].has_pose()) continue;
    s.track_of_frame[f] = static_cast<int>(s.track.frame.size());
    s.track.frame.push_back(static_cast<int>(f));
    s.track.t_s.push_back(s.vo.frames[f].t_s);
    s.track.cam_from_world.push_back(s.vo.frames[f].cam_from_world);
  }
  if (s.track.frame.size() < 2) return std::string("visual odometry tracked fewer than two frames");
  s.points = s.vo.points;
  s.anchor.assign(s.points.size(), -1);
  for (size_t k = 0; k < s.track.frame.size(); ++k) {
    const FrameResult& f = s.vo.frames[s.track.frame[k]];
    // Keyframes bring all their observations to C; the frames between them a
    // spread-out subset, enough to hold their pose (and keep the problem small).
    const size_t stride =
        f.keyframe ? 1
                   : std::max<size_t>(1, f.observations.size() / options.observations_per_frame);
    for (size_t i = 0; i < f.observations.size(); ++i) {
      const FrameObservation& o = f.observations[i];
      if (s.anchor[o.point] < 0) s.anchor[o.point] = static_cast<int>(k);
      if (i % stride == 0)
        s.observations.push_back({static_cast<int>(k), o.point, o.normalized, o.sigma_px});
    }
  }
  return std::string();
}

// gpr_events: the plate bars in the radargram.
Expected<std::string> GprEventsStage(Run& r) {
  const auto t0 = std::chrono::steady_clock::now();
  Expected<GprEvents> events = DetectPlateBars(r.dzt, r.options.gpr_events);
  if (!events.ok())
    return Status::Error((r.dataset / "gpr" / "line.dzt").string() + ": " +
                         events.status().message());
  r.events = std::move(*events);
  r.stages["gpr_events"] = {{"wall_s", Since(t0)},
                            {"bars", r.events.bars.size()},
                            {"time_zero_sample", r.events.time_zero_sample}};
  TS_RETURN_IF_ERROR(WriteGprBars(r.fused / "gpr_bars.csv", r.events.bars));
  if (r.events.bars.empty()) return std::string("no plate bars found in the radargram");
  return std::string();
}

// image_edges: the plates in each posed frame, associated across frames and
// triangulated (the plate map).
Expected<std::string> ImageEdgesStage(Run& r) {
  const auto t0 = std::chrono::steady_clock::now();
  State& s = r.s;
  std::vector<std::vector<PlateSighting>> sightings(r.frames.size());
  int sighted = 0;
  for (size_t f = 0; f < r.frames.size(); ++f) {
    if (s.track_of_frame[f] < 0) continue;
    const fs::path image = r.dataset / "camera" / r.frames[f].file;
    const cv::Mat bgr = cv::imread(image.string(), cv::IMREAD_COLOR);
    if (bgr.empty()) return Status::Error(image.string() + ": cannot read image");
    sightings[f] = DetectPlates(bgr, s.camera, s.rig.landmarks, r.options.image_edges);
    sighted += static_cast<int>(sightings[f].size());
    if (r.progress) r.progress("edges", f + 1, r.frames.size());
  }
  std::vector<char> has;
  const std::vector<Rigid3d> poses = FramePoses(s, &has);
  std::vector<Eigen::Vector3d> deck;
  for (const Eigen::Vector3d& p : s.points) {
    if (p.allFinite()) deck.push_back(p);
  }
  // An import without a map: the deck from features triangulated with its poses.
  size_t triangulated = 0;
  if (deck.size() < kMinDeckPoints) {
    Expected<std::vector<Eigen::Vector3d>> points =
        TriangulateWithPoses(r.dataset / "camera", r.frames, s.vo, r.options.vo.extractor);
    if (!points.ok()) return points.status();
    Warn(r, "the visual odometry brought " + std::to_string(deck.size()) +
                " map points: the deck plane is fitted to " + std::to_string(points->size()) +
                " points triangulated from the images with its poses");
    deck = std::move(*points);
    triangulated = deck.size();
  }
  s.plates = AssociatePlates(sightings, poses, has, deck);
  TriangulatePlates(s.plates, poses);
  int edges = 0;
  for (const PlateEdges& p : s.plates.plates) {
    for (const EdgeLine& e : p.edges) edges += e.valid;
  }
  r.stages["image_edges"] = {{"wall_s", Since(t0)},
                             {"sightings", sighted},
                             {"plates", s.plates.plates.size()},
                             {"edge_lines", edges},
                             {"deck_points_triangulated", triangulated}};
  TS_RETURN_IF_ERROR(WriteFrameOverlays(r.fused / "frame_overlays.csv", s.camera, s.vo, sightings,
                                        s.plates));
  if (edges == 0) return std::string("no plate edges found in the images");
  return std::string();
}

// virtual_poses and correspondence, at the scale the camera height suggests:
// the TSSMs.
Expected<std::string> CorrespondenceStage(Run& r) {
  State& s = r.s;
  auto t0 = std::chrono::steady_clock::now();
  s.metres_per_unit = MetresPerUnitFromHeight(s.track, s.rig.cam_from_gpr, s.plates.deck_normal,
                                              s.plates.deck_offset);
  r.crossings = FindCrossings(s.plates, s.track, s.rig.cam_from_gpr, s.metres_per_unit);
  r.stages["virtual_poses"] = {{"wall_s", Since(t0)},
                               {"crossings", r.crossings.size()},
                               {"metres_per_unit_from_height", s.metres_per_unit}};
  t0 = std::chrono::steady_clock::now();
  const CorrespondenceResult corr = MatchEvents(
      r.events.bars, r.crossings, GprTrack(s.track, s.rig.cam_from_gpr, s.metres_per_unit),
      s.metres_per_unit, r.options.correspondence);
  s.tssms = corr.tssms;
  r.stages["correspondence"] = {{"wall_s", Since(t0)},
                                {"bars", corr.bars},
                                {"traversals", corr.traversals},
                                {"matched_plates", corr.matched},
                                {"tssms", s.tssms.size()}};
  // A TSSM whose virtual pose is interpolated across frames without a pose.
  for (const Tssm& t : s.tssms) {
    const int k = t.crossing.k;
    if (k + 1 < static_cast<int>(s.track.frame.size()) &&
        s.track.frame[k + 1] - s.track.frame[k] > 1)
      Warn(r, "TSSM " + std::to_string(t.p) + " lies in a gap of the camera track: " +
                  "no pose from frame " + std::to_string(s.track.frame[k] + 1) + " to frame " +
                  std::to_string(s.track.frame[k + 1] - 1) +
                  "; its virtual pose is interpolated across the gap");
  }
  if (corr.matched < 2)
    return std::string("fewer than two plate crossings matched between camera and GPR");
  return std::string();
}

// scale: one global scale first (for the ablation), then the paper's local scales.
Expected<std::string> ScaleStage(Run& r) {
  State& s = r.s;
  const auto t0 = std::chrono::steady_clock::now();
  {
    State global = s;
    ApplyScales(EstimateGlobalScale(global.tssms, GprTrack(global.track, global.rig.cam_from_gpr,
                                                           global.metres_per_unit)),
                global.track, global.points, global.anchor);
    global.metres_per_unit = 1.0;
    Refresh(global);
    r.stages["global_scale"] = {{"tssms", TssmJson(global.tssms)}};
  }
  json segments = json::array();
  for (int pass = 0; pass < 2; ++pass) {
    // The second pass corrects what the first left over (the GPR offset is now metric).
    const LocalScales scales =
        EstimateLocalScales(s.tssms, GprTrack(s.track, s.rig.cam_from_gpr, s.metres_per_unit));
    if (scales.per_track.empty()) return std::string("the matched crossings give no local scale");
    ApplyScales(scales, s.track, s.points, s.anchor);
    s.metres_per_unit = 1.0;
    Refresh(s);
    if (pass == 0) {
      for (const ScaleSegment& seg : scales.segments)
        segments.push_back(
            {{"p_from", seg.p_from}, {"p_to", seg.p_to}, {"metres_per_unit", seg.scale}});
    }
  }
  r.stages["scale"] = {{"wall_s", Since(t0)}, {"segments", segments}, {"tssms", TssmJson(s.tssms)}};
  return std::string();
}

// sync, then optimize and re-sync until the association settles.
Expected<std::string> OptimizeStage(Run& r) {
  State& s = r.s;
  const FusionOptions& options = r.options;
  auto t0 = std::chrono::steady_clock::now();
  r.sync = SyncFrames(s.tssms, GprTrack(s.track, s.rig.cam_from_gpr, 1.0), r.scans_per_m);
  r.stages["sync"] = {{"wall_s", Since(t0)}, {"frames", r.sync.scan.size()}};
  if (options.use_plate_size)
    PatternConstraints(s, &r.pattern_xyz, &r.pattern_obs, &r.pattern_distances);
  Eq10Problem problem;
  problem.track = &s.track;
  problem.points = &s.points;
  problem.observations = &s.observations;
  problem.gpr_origin_in_cam = s.rig.cam_from_gpr.translation;
  problem.tssms = &s.tssms;
  problem.sync = &r.sync;
  problem.fx = s.camera.fx;
  problem.fy = s.camera.fy;
  problem.use_plate_size = options.use_plate_size;
  problem.pattern_points = &r.pattern_xyz;
  problem.pattern_observations = &r.pattern_obs;
  problem.pattern_distances = &r.pattern_distances;
  Eq10Options eq10 = options.optimize;
  json rounds = json::array();
  // A solve that ends where it started while G still asks for more has
  // stalled: counted, said, and never taken for convergence of the re-sync.
  int stalled = 0, solves_run = 0;
  double stalled_g = 0.0;
  bool resync_converged = false, last_round_stalled = false, stepped = false;
  t0 = std::chrono::steady_clock::now();
  for (int round = 0; round < options.max_resync_rounds + 1; ++round) {
    const std::vector<Eq10Step> steps = SolveEq10(problem, eq10);
    Refresh(s);
    json solves = json::array();
    last_round_stalled = false;
    for (const Eq10Step& st : steps) {
      const bool stall = st.Stalled(eq10.g_tolerance);
      ++solves_run;
      stepped = stepped || st.final_cost < st.initial_cost;
      if (stall) {
        ++stalled;
        stalled_g = std::max(stalled_g, st.max_g);
        last_round_stalled = true;
      }
      solves.push_back(StepJson(st, stall));
    }
    // Re-sync: the association of frames to scans from the optimised track.
    // The track is in true metres once kappa is estimated, the encoder's in kappa's.
    const FrameSync next = SyncFrames(s.tssms, GprTrack(s.track, s.rig.cam_from_gpr, 1.0),
                                      r.scans_per_m, problem.kappa);
    double change = 0.0;
    for (size_t k = 0; k < next.scan.size(); ++k)
      change = std::max(change, std::abs(next.scan[k] - r.sync.scan[k]));
    r.sync = next;
    rounds.push_back(
        {{"solves", solves}, {"max_scan_change", change}, {"tssms", TssmJson(s.tssms)}});
    if (round == 0) r.stages["optimized"] = {{"tssms", TssmJson(s.tssms)}};
    // Later rounds start where the last one ended.
    eq10.alpha0 = steps.back().alpha;
    eq10.beta0 = steps.back().beta;
    if (change < options.resync_tolerance_scans) {
      resync_converged = !last_round_stalled;
      break;
    }
  }
  // A solve that took no step is said, not passed over.
  if (!stepped)
    Warn(r,
         "eq. (10) took no step: every solve ended at its initial cost, so the "
         "optimised track is the scale stage's");
  if (stepped && stalled > 0)
    Warn(r, "eq. (10): " + std::to_string(stalled) + " of " + std::to_string(solves_run) +
                " solves stalled (no step while the largest |r_G|, " + FormatDouble(stalled_g) +
                ", was above optimize.g_tolerance)");
  if (last_round_stalled)
    Warn(r, "the re-sync stopped on a stalled solve, not on a settled association");
  r.stages["optimize"] = {{"wall_s", Since(t0)},
                          {"stepped", stepped},
                          {"stalled_solves", stalled},
                          {"resync_converged", resync_converged},
                          {"rounds", rounds},
                          {"kappa", problem.kappa},
                          {"pattern_distances", r.pattern_distances.size()}};
  r.kappa = problem.kappa;
  r.summary.encoder_scale = problem.kappa;
  return std::string();
}

// Uncertainty, a documented approximation (README "Uncertainty"): each
// TSSM's along-track localisation (the GPR's scan spacing, uniform, and half
// a pixel of the camera's edge at the GPR origin's depth) and the encoder's
// scale, whose error scales every distance: the crew's wheel calibration, or
// with the plate size the scatter of the fitted plate distances over their
// number. Returns each TSSM's 1 sigma.
std::vector<double> Uncertainty(Run& r) {
  const State& s = r.s;
  const double depth_m = s.rig.cam_from_gpr.translation.norm();
  const double edge_sigma_m = std::hypot(1.0 / (r.scans_per_m * std::sqrt(12.0)),
                                         kEdgeSigmaPx * depth_m / s.camera.fx);
  double scale_sigma = s.rig.encoder_scale_sigma;
  std::string scale_source = "rig.yaml encoder.scale_sigma";
  if (r.options.use_plate_size && !r.pattern_distances.empty()) {
    double sum_sq = 0.0;
    for (const PatternDistance& d : r.pattern_distances)
      sum_sq += std::pow((r.pattern_xyz[d.a] - r.pattern_xyz[d.b]).norm() / d.distance_m - 1.0, 2);
    const double n = static_cast<double>(r.pattern_distances.size());
    scale_sigma = std::max(kMinScaleSigma, std::sqrt(sum_sq / n) / std::sqrt(n));
    scale_source = "plate size";
  }
  std::vector<double> tssm_sigma;
  for (const Tssm& t : s.tssms) {
    const double d = (t.crossing.gpr - s.tssms.front().crossing.gpr).norm();
    tssm_sigma.push_back(t.p == s.tssms.front().p
                             ? edge_sigma_m
                             : std::hypot(std::sqrt(2.0) * edge_sigma_m, scale_sigma * d));
  }
  r.report["uncertainty"] = {{"tssm_sigma_m", edge_sigma_m},
                             {"encoder_scale_sigma", scale_sigma},
                             {"encoder_scale_sigma_from", scale_source}};
  return tssm_sigma;
}

// georef: every scan posed in W, and the fused files.
Expected<std::string> GeorefStage(Run& r) {
  const State& s = r.s;
  const std::vector<double> tssm_sigma = Uncertainty(r);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<GeorefScan> scans =
      Georeference(r.dzt.scans(), r.scans_per_m, s.track, r.sync, s.rig.cam_from_gpr);
  const auto unposed = static_cast<size_t>(
      std::count_if(scans.begin(), scans.end(), [](const GeorefScan& g) { return !g.posed; }));
  r.stages["georef"] = {{"wall_s", Since(t0)}, {"scans", scans.size()}, {"scans_unposed", unposed}};
  if (unposed > scans.size() / 100)
    Warn(r, std::to_string(unposed) + " of " + std::to_string(scans.size()) +
                " GPR scans have no camera pose of their own (before the first or after "
                "the last posed frame, or across frames without a pose); gpr_scans.csv "
                "marks them posed 0");
  TS_RETURN_IF_ERROR(WriteCameraTrajectory(r.fused / "camera_trajectory.tum", s.track));
  TS_RETURN_IF_ERROR(WriteGprScans(r.fused / "gpr_scans.csv", scans));
  TS_RETURN_IF_ERROR(WriteTssms(r.fused / "tssm.csv", s.tssms, s.track, tssm_sigma));
  TS_RETURN_IF_ERROR(WriteLandmarksPly(r.fused / "landmarks.ply", s.points, s.plates));
  TS_RETURN_IF_ERROR(WriteTrajectoryPly(r.fused / "trajectory.ply", s.track, scans));
  Expected<Bscan> radargram = ProcessForDisplay(r.dzt, 0, DisplayChain());
  if (!radargram.ok()) return radargram.status();
  TS_RETURN_IF_ERROR(WriteGprCurtainPly(r.fused / "gpr_curtain.ply", scans, *radargram,
                                        r.dzt.headers[0].rhf_epsr, s.plates.deck_normal));
  r.report["encoder_scale"] = r.kappa;
  r.report["frame_scans"] = r.sync.scan;
  r.report["frame_index"] = s.track.frame;
  return std::string();
}

// The stages in order (DESIGN.md section 4).
constexpr std::pair<const char*, StageFn> kStages[] = {
    {"vo", VoStage},         {"gpr_events", GprEventsStage},   {"image_edges", ImageEdgesStage},
    {"correspondence", CorrespondenceStage}, {"scale", ScaleStage}, {"optimize", OptimizeStage},
    {"georef", GeorefStage}};

// The inputs other than the images, and the run's provenance.
Status ReadInputs(Run& r) {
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
  Expected<std::string> dataset_hash = DatasetHash(r.dataset);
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

}  // namespace

Expected<FusionSummary> Fuse(const fs::path& dataset, const fs::path& out_dir,
                             const FusionOptions& options, const StageProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  TS_RETURN_IF_ERROR(options.Check());
  Expected<StagedDir> fused = StagedDir::Create(out_dir / "fused");
  if (!fused.ok()) return fused.status();
  // The configuration this run used, every key resolved.
  TS_RETURN_IF_ERROR(
      WriteTextFile(fused->path() / "fusion_config.yaml", FormatFusionOptions(options)));
  Run r(dataset, options, progress, fused->path());
  TS_RETURN_IF_ERROR(ReadInputs(r));
  // The stages in turn, until one cannot go on: that stage and its reason
  // are the result (a failed fusion still writes what it has).
  std::string failed_stage, reason;
  for (const auto& [name, stage] : kStages) {
    Expected<std::string> outcome = stage(r);
    if (!outcome.ok()) return outcome.status();
    if (!outcome->empty()) {
      failed_stage = name;
      reason = *outcome;
      break;
    }
  }
  FusionSummary& summary = r.summary;
  summary.ok = reason.empty();
  summary.reason = reason;
  for (const json& w : r.warnings) summary.warnings.push_back(w.get<std::string>());
  summary.tssms = static_cast<int>(r.s.tssms.size());
  summary.wall_s = Since(start);
  r.report["status"] = summary.ok ? "ok" : "failed";
  if (!summary.ok) {
    r.report["reason"] = reason;
    r.report["failed_stage"] = failed_stage;
  }
  r.report["stages"] = r.stages;
  r.report["warnings"] = r.warnings;
  r.report["wall_s"] = summary.wall_s;
  TS_RETURN_IF_ERROR(WriteTextFile(fused->path() / "fusion.json", r.report.dump(2) + "\n"));
  TS_RETURN_IF_ERROR(fused->Commit());
  return summary;
}

}  // namespace trisense::core
