// The fusion stages: the sensors brought together (TSSMs, scale, sync and
// eq. (10), the georeferenced scans) and the result checked.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/fusion/fused_outputs.h"
#include "core/fusion/stages.h"
#include "core/georef/georef.h"
#include "core/gpr/display_chain.h"
#include "core/scale/local_scale.h"

namespace trisense::core {

namespace {

// The camera's plate-edge localisation, 1 sigma (the uncertainty's model).
constexpr double kEdgeSigmaPx = 0.5;
// The plate size fixes the scale no better than this (relative).
constexpr double kMinScaleSigma = 1e-4;

// Uncertainty, a documented approximation (docs/outputs.md, "Uncertainty"):
// each TSSM's along-track localisation (the GPR's scan spacing, uniform, and
// half a pixel of the camera's edge at the GPR origin's depth), the
// encoder's scale, whose error scales every distance (the crew's wheel
// calibration, or with the plate size the plate edges' scatter,
// PlateSizeScaleSigma), and the wheel's random walk (its slips, rig.yaml;
// none once the plate size measures the distances and G is weighed by the
// encoder's noise). A position relative to the first TSSM's GPR origin, as
// its camera pose places it, also carries the rig's calibration (rig.yaml's
// 1 sigma of T_cam_from_gpr: a fixed offset of every GPR origin) and the
// camera's pitch error at that pose, which tilts the track about it
// (VoPitchSigma): at distance d, sqrt(2 edge^2 + (scale d)^2 + walk^2 d +
// rig^2 + (rotation d)^2); the first TSSM's own, sqrt(edge^2 + rig^2).
struct UncertaintyModel {
  double edge_sigma_m = 0.0;
  double scale_sigma = 0.0;
  double walk_sigma_m_per_sqrt_m = 0.0;
  double rig_sigma_m = 0.0;
  double rotation_sigma_rad = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the first TSSM's GPR origin
  double RelativeSigma(const Eigen::Vector3d& x) const {
    const double d = (x - origin).norm();
    return std::sqrt(2.0 * edge_sigma_m * edge_sigma_m + scale_sigma * scale_sigma * d * d +
                     walk_sigma_m_per_sqrt_m * walk_sigma_m_per_sqrt_m * d +
                     rig_sigma_m * rig_sigma_m + rotation_sigma_rad * rotation_sigma_rad * d * d);
  }
  double OriginSigma() const { return std::hypot(edge_sigma_m, rig_sigma_m); }
};

// The rig calibration's 1 sigma at a GPR origin: the translation's on each
// axis, and the rotation's about the two axes across the lever arm.
double RigSigma(const Rig& rig) {
  const double lever = rig.cam_from_gpr.translation.norm() * rig.cam_from_gpr_sigma_rad;
  return std::sqrt(3.0 * rig.cam_from_gpr_sigma_m * rig.cam_from_gpr_sigma_m + 2.0 * lever * lever);
}

// The camera's pitch error at one pose (about the lateral axis: it tilts
// the track up or down about that pose), from how far each pose's
// orientation departs from the mean of its neighbours' (white noise of
// sigma leaves a residual of sigma sqrt(1.5); the cart's own slow sway leaves
// little). Its heading's error is not measured so: the cart's own yaw, in
// its wander and turns, changes from frame to frame far more.
double VoPitchSigma(const CameraTrack& track, const Eigen::Vector3d& up) {
  double sum = 0.0;
  int n = 0;
  for (size_t i = 1; i + 1 < track.cam_from_world.size(); ++i) {
    if (track.frame[i + 1] - track.frame[i - 1] != 2) continue;
    const Eigen::Quaterniond before = track.cam_from_world[i - 1].rotation.conjugate();
    const Eigen::Quaterniond here = track.cam_from_world[i].rotation.conjugate();
    const Eigen::Quaterniond after = track.cam_from_world[i + 1].rotation.conjugate();
    const Eigen::Vector3d along = track.cam_from_world[i + 1].Inverse().translation -
                                  track.cam_from_world[i - 1].Inverse().translation;
    const Eigen::Vector3d across = up.cross(along);
    if (across.norm() <= 1e-9) continue;
    const Eigen::AngleAxisd residual(here * before.slerp(0.5, after).conjugate());
    const Eigen::Vector3d rv = residual.angle() * residual.axis();
    sum += std::pow(rv.dot(across.normalized()), 2);
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n / 1.5) : 0.0;
}

// A TSSM's along-track localisation, 1 sigma: the GPR's scan spacing
// (uniform) and half a pixel of the camera's edge at the GPR origin's depth.
double EdgeSigma(const FusionRun& r) {
  const State& s = r.s;
  const double depth_m = s.rig.cam_from_gpr.translation.norm();
  return std::hypot(1.0 / (r.scans_per_m * std::sqrt(12.0)), kEdgeSigmaPx * depth_m / s.camera.fx);
}

UncertaintyModel Uncertainty(FusionRun& r) {
  const State& s = r.s;
  const double edge_sigma_m = EdgeSigma(r);
  double scale_sigma = s.rig.encoder_scale_sigma;
  double walk_sigma = s.rig.encoder_walk_sigma_m_per_sqrt_m;
  std::string scale_source = "rig.yaml encoder.scale_sigma";
  // With the plate size on a single edge, no scatter: the wheel's calibration stays the scale's.
  if (r.options.use_plate_size && r.plate_scale.sigma >= 0.0) {
    if (r.g_measured) walk_sigma = 0.0;  // the camera measures the distances
    scale_sigma = std::max(kMinScaleSigma, r.plate_scale.sigma);
    scale_source = "plate size";
  }
  r.report["uncertainty"] = {{"tssm_sigma_m", edge_sigma_m},
                             {"encoder_scale_sigma", scale_sigma},
                             {"encoder_scale_sigma_from", scale_source},
                             {"encoder_walk_sigma_m_per_sqrt_m", walk_sigma},
                             {"encoder_turn_walk_sigma_m_per_sqrt_m",
                              walk_sigma > 0.0 && s.rig.encoder_turn_walk_sigma_m_per_sqrt_m > 0.0
                                  ? s.rig.encoder_turn_walk_sigma_m_per_sqrt_m
                                  : walk_sigma}};
  if (r.options.use_plate_size) {
    r.report["uncertainty"]["plate_edges"] = r.plate_scale.edges;
    r.report["uncertainty"]["plate_edges_effective"] = r.plate_scale.effective_edges;
  }
  const double rig_sigma = RigSigma(s.rig);
  const double rotation_sigma = VoPitchSigma(s.track, s.plates.deck_normal);
  r.report["uncertainty"]["rig_sigma_m"] = rig_sigma;
  r.report["uncertainty"]["vo_pitch_sigma_rad"] = rotation_sigma;
  return {edge_sigma_m, scale_sigma,    walk_sigma,
          rig_sigma,    rotation_sigma, s.tssms.front().crossing.gpr};
}

}  // namespace

// virtual_poses and correspondence, at the scale the camera height suggests:
// the TSSMs.
Expected<StageOutcome> CorrespondenceStage(FusionRun& r) {
  State& s = r.s;
  auto t0 = std::chrono::steady_clock::now();
  s.metres_per_unit = MetresPerUnitFromHeight(s.track, s.rig.cam_from_gpr, s.plates.frame_deck);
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
    return StageOutcome::Stop("fewer than two plate crossings matched between camera and GPR");
  return StageOutcome::GoOn();
}

// scale: the paper's local scales (eq. 2).
Expected<StageOutcome> ScaleStage(FusionRun& r) {
  State& s = r.s;
  const auto t0 = std::chrono::steady_clock::now();
  json segments = json::array();
  for (int pass = 0; pass < 2; ++pass) {
    // The second pass corrects what the first left over (the GPR offset is now metric).
    const LocalScales scales =
        EstimateLocalScales(s.tssms, GprTrack(s.track, s.rig.cam_from_gpr, s.metres_per_unit));
    if (scales.per_track.empty())
      return StageOutcome::Stop("the matched crossings give no local scale");
    ApplyScales(scales, s.track, s.points, s.anchor);
    s.metres_per_unit = 1.0;
    Refresh(s, r.options.correspondence.refresh_max_shift_s);
    if (pass == 0) {
      for (const ScaleSegment& seg : scales.segments)
        segments.push_back(
            {{"p_from", seg.p_from}, {"p_to", seg.p_to}, {"metres_per_unit", seg.scale}});
    }
  }
  r.stages["scale"] = {{"wall_s", Since(t0)}, {"segments", segments}, {"tssms", TssmJson(s.tssms)}};
  return StageOutcome::GoOn();
}

namespace {

// Eq. (10) over the run's state: the track, the map, the TSSMs and the sync
// (and the plate pattern with the plate size).
PenalisedFusionProblem PenalisedProblemOf(FusionRun& r) {
  State& s = r.s;
  PenalisedFusionProblem problem;
  problem.track = &s.track;
  problem.points = &s.points;
  problem.observations = &s.observations;
  problem.gpr_origin_in_cam = s.rig.cam_from_gpr.translation;
  problem.tssms = &s.tssms;
  problem.sync = &r.sync;
  problem.scans_per_m = r.scans_per_m;
  problem.fx = s.camera.fx;
  problem.fy = s.camera.fy;
  problem.use_plate_size = r.options.use_plate_size;
  problem.pattern_points = &r.pattern_xyz;
  problem.pattern_observations = &r.pattern_obs;
  problem.pattern_distances = &r.pattern_distances;
  problem.edge_sigma_m = EdgeSigma(r);
  problem.encoder_walk_sigma_m_per_sqrt_m = s.rig.encoder_walk_sigma_m_per_sqrt_m;
  problem.encoder_turn_walk_sigma_m_per_sqrt_m = s.rig.encoder_turn_walk_sigma_m_per_sqrt_m;
  problem.turn_m = r.turn_m;
  problem.refresh_tssms = [&s, &r] { Refresh(s, r.options.correspondence.refresh_max_shift_s); };
  return problem;
}

// What the steps came to. A solve that ends where it started while G still
// asks for more has stalled: counted, said, and never taken for convergence
// of the re-sync.
struct SolveTally {
  int stalled = 0, solves = 0;
  double stalled_g = 0.0;
  bool stepped = false, last_stalled = false;

  json Step(const ContinuationStep& st, double g_tolerance) {
    last_stalled = st.Stalled(g_tolerance);
    ++solves;
    stepped = stepped || st.final_cost < st.initial_cost;
    if (last_stalled) {
      ++stalled;
      stalled_g = std::max(stalled_g, st.max_g);
    }
    return StepJson(st, last_stalled);
  }

  // A solve that took no step, or stalled, is said, not passed over.
  void Warnings(FusionRun& r) const {
    if (!stepped)
      Warn(r,
           "eq. (10) took no step: every solve ended at its initial cost, so the "
           "optimised track is the scale stage's");
    if (stepped && stalled > 0)
      Warn(r, "eq. (10): " + std::to_string(stalled) + " of " + std::to_string(solves) +
                  " solves stalled (no step while the largest |r_G|, " + FormatDouble(stalled_g) +
                  ", was above optimize.g_tolerance)");
    if (last_stalled)
      Warn(r, "the re-sync stopped on a stalled solve, not on a settled association");
  }
};

}  // namespace

// sync, then eq. (10)'s continuation, re-synced after each step until G
// holds (or, weighed by the encoder's noise, at once) and the association
// settles. Each step is a round of fusion.json
// (its solve, the scans the re-sync moved, the TSSMs after it); `optimized`
// is the first step's TSSMs, before any re-sync.
Expected<StageOutcome> OptimizeStage(FusionRun& r) {
  State& s = r.s;
  const FusionOptions& options = r.options;
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<Eigen::Vector3d> gpr = GprTrack(s.track, s.rig.cam_from_gpr, 1.0);
  r.sync = SyncFrames(s.tssms, gpr, r.scans_per_m);
  r.stages["sync"] = {{"wall_s", Since(t0)}, {"frames", r.sync.scan.size()}};
  // Once, from this track: the plates lie on the straights, so the TSSMs'
  // moves in eq. (10) (a few centimetres) leave each span's turns as they are.
  r.turn_m = TravelInTurns(s.tssms, gpr, r.sync.l_m, options.optimize.turn_window_m,
                           options.optimize.turn_heading_rad);
  if (options.use_plate_size) {
    PatternConstraints(s, &r.pattern_xyz, &r.pattern_obs, &r.pattern_distances);
    r.plate_scale = PlateSizeScaleSigma(r.pattern_xyz, r.pattern_distances);
  }
  PenalisedFusionProblem problem = PenalisedProblemOf(r);
  const GChiSquare g_start = GNoiseChiSquare(problem);
  json rounds = json::array();
  SolveTally tally;
  t0 = std::chrono::steady_clock::now();
  const std::vector<ContinuationStep> steps =
      SolvePenalisedFusion(problem, options.optimize, [&](const ContinuationStep& step) {
        rounds.push_back({{"solves", json::array({tally.Step(step, options.optimize.g_tolerance)})},
                          {"max_scan_change",
                           step.max_scan_change < 0 ? json(nullptr) : json(step.max_scan_change)},
                          {"tssms", TssmJson(s.tssms)}});
        if (rounds.size() == 1) r.stages["optimized"] = {{"tssms", TssmJson(s.tssms)}};
      });
  tally.Warnings(r);
  const ContinuationStep& last = steps.back();
  r.g_measured = last.beta == 0.0;
  const bool resync_converged = last.max_scan_change >= 0 &&
                                last.max_scan_change < options.optimize.resync_tolerance_scans &&
                                !tally.last_stalled;
  r.stages["optimize"] = {{"wall_s", Since(t0)},
                          {"stepped", tally.stepped},
                          {"stalled_solves", tally.stalled},
                          {"resync_converged", resync_converged},
                          {"g_converged", last.max_g < options.optimize.g_tolerance},
                          {"g_measured", r.g_measured},
                          {"g_chi2_start", g_start.chi2},
                          {"g_pairs", g_start.pairs},
                          {"rounds", rounds},
                          {"kappa", problem.kappa},
                          {"pattern_distances", r.pattern_distances.size()}};
  r.kappa = problem.kappa;
  r.summary.encoder_scale = problem.kappa;
  return StageOutcome::GoOn();
}

// georef: every scan posed in W, and the fused files.
Expected<StageOutcome> GeorefStage(FusionRun& r) {
  const State& s = r.s;
  const UncertaintyModel uncertainty = Uncertainty(r);
  std::vector<double> tssm_sigma;
  for (const Tssm& t : s.tssms) {
    tssm_sigma.push_back(t.p == s.tssms.front().p ? uncertainty.OriginSigma()
                                                  : uncertainty.RelativeSigma(t.crossing.gpr));
  }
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
  std::vector<double> scan_sigma;
  for (const GeorefScan& g : scans)
    scan_sigma.push_back(uncertainty.RelativeSigma(g.world_from_gpr.translation));
  TS_RETURN_IF_ERROR(WriteGprScans(r.fused / "gpr_scans.csv", scans, scan_sigma));
  TS_RETURN_IF_ERROR(WriteTssms(r.fused / "tssm.csv", s.tssms, s.track, tssm_sigma));
  const std::vector<PointQuality> quality =
      AssessPoints(s.points, s.vo, s.track, s.track_of_frame, s.camera, r.options.export_map);
  std::vector<char> trusted(quality.size(), 0);
  size_t mapped = 0, exported = 0;
  for (size_t i = 0; i < quality.size(); ++i) {
    trusted[i] = quality[i].trusted;
    mapped += s.points[i].allFinite();
    exported += quality[i].trusted;
  }
  r.stages["georef"]["map_points"] = mapped;
  r.stages["georef"]["map_points_exported"] = exported;
  TS_RETURN_IF_ERROR(WriteLandmarksPly(r.fused / "landmarks.ply", s.points, trusted, s.plates));
  TS_RETURN_IF_ERROR(WriteTrajectoryPly(r.fused / "trajectory.ply", s.track, scans));
  {
    std::vector<char> has;
    const std::vector<Rigid3d> poses = FramePoses(s, &has);
    std::vector<double> frame_t;
    for (const FrameResult& f : s.vo.frames) frame_t.push_back(f.t_s);
    TS_RETURN_IF_ERROR(WritePlates(r.fused / "plates.csv", s.plates, poses, has, frame_t));
  }
  Expected<Bscan> radargram = ProcessForDisplay(r.dzt, 0, DisplayChain());
  if (!radargram.ok()) return radargram.status();
  TS_RETURN_IF_ERROR(WriteGprCurtainPly(r.fused / "gpr_curtain.ply", scans, *radargram,
                                        r.dzt.headers[0].rhf_epsr, s.plates.deck_normal));
  r.report["encoder_scale"] = r.kappa;
  r.report["frame_scans"] = r.sync.scan;
  r.report["frame_index"] = s.track.frame;
  return StageOutcome::GoOn();
}

// plausibility: the fused track against the encoder between consecutive
// TSSMs. The encoder errs over a segment by its scale error and a few slips
// (rig.yaml's walk sigma says how many); a track that disagrees by far more
// has lost its scale or its shape (a VO
// that jumped across a gap, a crossing matched to the wrong bar), and the
// run fails saying where, rather than report a distance no one should trust.
// The encoder is compared with the fused path's length (the arc the wheel
// ran), never with a straight line: a weaving cart runs further than the
// chord. Between the two edges of one plate the cart runs forward, so there
// the track must not fold back (a track folded back keeps its length): its
// progress along the chord from edge to edge may fall back by no more than
// the tolerance. The fused files stay for inspection.
namespace {

// How far the track between two crossings falls back along the direction
// it entered in: the largest drop of its progress from the furthest it had
// come (a weaving cart's heading stays well within 90 degrees of it).
double FoldBack(const std::vector<Eigen::Vector3d>& gpr, const Crossing& a, const Crossing& b) {
  if (a.k + 1 >= static_cast<int>(gpr.size())) return 0.0;
  const Eigen::Vector3d entry = gpr[a.k + 1] - gpr[a.k];
  if (entry.norm() <= 0.0) return 0.0;
  const Eigen::Vector3d u = entry.normalized();
  double furthest = 0.0, back = 0.0;
  const auto visit = [&](const Eigen::Vector3d& p) {
    const double along = (p - a.gpr).dot(u);
    furthest = std::max(furthest, along);
    back = std::max(back, furthest - along);
  };
  for (int k = a.k + 1; k <= b.k && k < static_cast<int>(gpr.size()); ++k) visit(gpr[k]);
  visit(b.gpr);
  return back;
}

}  // namespace

Expected<StageOutcome> PlausibilityStage(FusionRun& r) {
  const State& s = r.s;
  const FusionOptions& o = r.options;
  const std::vector<Eigen::Vector3d> gpr = GprTrack(s.track, s.rig.cam_from_gpr, 1.0);
  json segments = json::array();
  std::string reason;
  double worst = 0.0;
  const double edge_m = EdgeSigma(r);
  const auto check = [&](const Tssm& a, const Tssm& b, double turn_m, double fused_m,
                         const char* what) {
    const double encoder_m = b.l_m - a.l_m;
    const double off = std::abs(fused_m - encoder_m);
    const double noise_m = std::sqrt(2.0 * edge_m * edge_m +
                                     EncoderWalkVariance(s.rig.encoder_walk_sigma_m_per_sqrt_m,
                                                         s.rig.encoder_turn_walk_sigma_m_per_sqrt_m,
                                                         encoder_m, turn_m));
    worst = std::max(worst, off / std::max(encoder_m, o.plausibility.min_tolerance_m));
    if (off <=
            std::max({o.plausibility.min_tolerance_m, o.plausibility.max_disagreement * encoder_m,
                      o.plausibility.encoder_sigmas * noise_m}) ||
        !reason.empty())
      return;
    char text[200];
    std::snprintf(text, sizeof text,
                  "the fused track and the encoder disagree between TSSMs %d and %d: %.3f m %s, "
                  "%.3f m of encoder",
                  a.p, b.p, fused_m, what, encoder_m);
    reason = text;
  };
  for (size_t i = 1; i < s.tssms.size(); ++i) {
    const Tssm& a = s.tssms[i - 1];
    const Tssm& b = s.tssms[i];
    // The encoder counts kappa of its metres for each metre of track.
    const double track_m = r.kappa * TrackLength(gpr, a.crossing.k, a.crossing.fraction,
                                                 b.crossing.k, b.crossing.fraction);
    const double turn_m = i < r.turn_m.size() ? r.turn_m[i] : 0.0;
    check(a, b, turn_m, track_m, "of track");
    json segment = {{"p_from", a.p},
                    {"p_to", b.p},
                    {"track_m", track_m},
                    {"encoder_m", b.l_m - a.l_m},
                    {"encoder_in_turns_m", turn_m}};
    if (a.crossing.plate == b.crossing.plate && a.crossing.entering && !b.crossing.entering) {
      const double back_m = r.kappa * FoldBack(gpr, a.crossing, b.crossing);
      segment["straight_m"] = r.kappa * (b.crossing.gpr - a.crossing.gpr).norm();
      segment["fold_back_m"] = back_m;
      if (back_m > o.plausibility.min_tolerance_m && reason.empty()) {
        char text[200];
        std::snprintf(text, sizeof text,
                      "the fused track folds back by %.3f m across the plate between TSSMs %d "
                      "and %d (%.3f m of track, %.3f m of encoder)",
                      back_m, a.p, b.p, track_m, b.l_m - a.l_m);
        reason = text;
      }
    }
    segments.push_back(segment);
  }
  r.stages["plausibility"] = {{"segments", segments}, {"worst_disagreement", worst}};
  return reason.empty() ? StageOutcome::GoOn() : StageOutcome::Stop(reason);
}

}  // namespace trisense::core
