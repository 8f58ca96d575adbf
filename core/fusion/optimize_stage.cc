// optimize: the sync, eq. (10)'s continuation and the re-syncs.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/fusion/stages.h"
#include "core/fusion/uncertainty.h"

namespace trisense::core {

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
  problem.sync = &r.s.sync;
  problem.scans_per_m = r.scans_per_m;
  problem.fx = s.camera.fx;
  problem.fy = s.camera.fy;
  problem.use_plate_size = r.options.use_plate_size;
  problem.pattern_points = &r.s.pattern_xyz;
  problem.pattern_observations = &r.s.pattern_obs;
  problem.pattern_distances = &r.s.pattern_distances;
  problem.edge_sigma_m = EdgeSigma(r);
  problem.encoder_walk_sigma_m_per_sqrt_m = s.rig.encoder_walk_sigma_m_per_sqrt_m;
  problem.encoder_turn_walk_sigma_m_per_sqrt_m = s.rig.encoder_turn_walk_sigma_m_per_sqrt_m;
  problem.turn_m = r.s.turn_m;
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
  r.s.sync = SyncFrames(s.tssms, gpr, r.scans_per_m);
  r.stages["sync"] = {{"wall_s", Since(t0)}, {"frames", r.s.sync.scan.size()}};
  // Once, from this track: the plates lie on the straights, so the TSSMs'
  // moves in eq. (10) (a few centimetres) leave each span's turns as they are.
  r.s.turn_m = TravelInTurns(s.tssms, gpr, r.s.sync.l_m, options.optimize.turn_window_m,
                             options.optimize.turn_heading_rad);
  if (options.use_plate_size) {
    PatternConstraints(s, &r.s.pattern_xyz, &r.s.pattern_obs, &r.s.pattern_distances);
    r.s.plate_scale = PlateSizeScaleSigma(r.s.pattern_xyz, r.s.pattern_distances);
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
  r.s.g_measured = last.beta == 0.0;
  const bool resync_converged = last.max_scan_change >= 0 &&
                                last.max_scan_change < options.optimize.resync_tolerance_scans &&
                                !tally.last_stalled;
  r.stages["optimize"] = {{"wall_s", Since(t0)},
                          {"stepped", tally.stepped},
                          {"stalled_solves", tally.stalled},
                          {"resync_converged", resync_converged},
                          {"g_converged", last.max_g < options.optimize.g_tolerance},
                          {"g_measured", r.s.g_measured},
                          {"g_chi2_start", g_start.chi2},
                          {"g_pairs", g_start.pairs},
                          {"rounds", rounds},
                          {"kappa", problem.kappa},
                          {"pattern_distances", r.s.pattern_distances.size()}};
  r.s.kappa = problem.kappa;
  r.summary.encoder_scale = problem.kappa;
  return StageOutcome::GoOn();
}

}  // namespace trisense::core
