// Eq. (10) on a synthetic survey with a known answer: a camera 1.2 m above a
// textured deck, 40 frames 0.1 m apart, two plates and an exact encoder. The
// map it starts from is the truth shrunk by 3 % with a 1 % drift (what a
// monocular map looks like after a rough scale) and tilted a little; the
// continuation must bring every camera centre back to the truth (within G's
// tolerance) and every G residual under it. With the plate size, an encoder that
// over-counts by 3 % is found out: kappa comes back as 1.03.
#include "core/optimize/fusion_optimizer.h"

#include <gtest/gtest.h>

#include <random>

namespace trisense::core {
namespace {

using Eigen::Vector3d;

constexpr int kFrames = 40;
const Vector3d kOriginInCam(0.03, 0.0, 1.2);  // the GPR origin on the deck, 3 cm ahead

struct Survey {
  CameraTrack truth, start;
  std::vector<Vector3d> points_truth, points;
  std::vector<TrackObservation> observations;
  std::vector<Tssm> tssms;
  FrameSync sync;
  std::vector<Vector3d> pattern_truth, pattern;
  std::vector<TrackObservation> pattern_observations;
  std::vector<PatternDistance> pattern_distances;
};

Eigen::Vector3d Centre(const Rigid3d& cam_from_world) {
  return cam_from_world.Inverse().translation;
}

std::optional<Eigen::Vector2d> Normalized(const Rigid3d& cam_from_world, const Vector3d& x) {
  const Vector3d c = cam_from_world * x;
  const Eigen::Vector2d n = c.head<2>() / c.z();
  if (c.z() <= 0 || std::abs(n.x()) > 0.5 || std::abs(n.y()) > 0.38) return std::nullopt;
  return n;
}

std::vector<TrackObservation> Observe(const CameraTrack& track,
                                      const std::vector<Vector3d>& points) {
  std::vector<TrackObservation> out;
  for (int k = 0; k < kFrames; ++k) {
    for (size_t i = 0; i < points.size(); ++i) {
      if (const auto n = Normalized(track.cam_from_world[k], points[i]))
        out.push_back({k, static_cast<int>(i), *n, 1.0});
    }
  }
  return out;
}

Survey MakeSurvey(double encoder_scale) {
  Survey s;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Vector3d::UnitX()));
  for (int k = 0; k < kFrames; ++k) {
    const double x = 0.1 * k;
    const Vector3d centre(x, 0.02 * std::sin(x), 1.2);
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.01 * std::cos(x), Vector3d::UnitZ()));
    s.truth.frame.push_back(k);
    s.truth.t_s.push_back(0.2 * k);
    s.truth.cam_from_world.push_back(
        Rigid3d(down * yaw.conjugate(), -(down * yaw.conjugate() * centre)));
  }
  for (int i = 0; i < 600; ++i)
    s.points_truth.push_back({2.0 + 2.6 * u(rng), 0.7 * u(rng), 0.005 * u(rng)});
  s.observations = Observe(s.truth, s.points_truth);
  // The GPR origin's true track, its crossings of the plates' edges at
  // x = 1.0, 1.6, 2.5, 3.1, and the encoder: 10 m at the start, times encoder_scale.
  std::vector<Vector3d> g;
  for (const Rigid3d& p : s.truth.cam_from_world)
    g.push_back(p.rotation.conjugate() * (kOriginInCam - p.translation));
  std::vector<double> along = {0.0};
  for (int k = 1; k < kFrames; ++k) along.push_back(along.back() + (g[k] - g[k - 1]).norm());
  const double edges[4] = {1.0, 1.6, 2.5, 3.1};
  for (int e = 0; e < 4; ++e) {
    int k = 0;
    while (g[k + 1].x() < edges[e]) ++k;
    Tssm t;
    t.p = e + 1;
    t.crossing.k = k;
    t.crossing.fraction = (edges[e] - g[k].x()) / (g[k + 1].x() - g[k].x());
    t.crossing.entering = e % 2 == 0;
    t.l_m = 10.0 + encoder_scale * (along[k] + t.crossing.fraction * (along[k + 1] - along[k]));
    t.scan = 390.0 * t.l_m;
    s.tssms.push_back(t);
  }
  for (int k = 0; k < kFrames; ++k) {
    s.sync.l_m.push_back(10.0 + encoder_scale * along[k]);
    s.sync.scan.push_back(390.0 * s.sync.l_m.back());
  }
  // The plates' corners as pattern points, 0.6 m apart along x.
  for (double x : {1.0, 1.6, 2.5, 3.1}) {
    for (double y : {-0.15, 0.15}) s.pattern_truth.push_back({x, y, 0.0});
  }
  s.pattern_observations = Observe(s.truth, s.pattern_truth);
  for (int a : {0, 1, 4, 5}) s.pattern_distances.push_back({a, a + 2, 0.6});
  // The start: shrunk about the first centre by 3 % growing to 4 %, each
  // orientation off by up to 0.3 degrees; the points with the same scale.
  const Vector3d c0 = Centre(s.truth.cam_from_world[0]);
  s.start = s.truth;
  for (int k = 1; k < kFrames; ++k) {
    const double shrink = 0.97 - 0.01 * k / kFrames;
    const Rigid3d& p = s.truth.cam_from_world[k];
    const Eigen::Quaterniond tilt(
        Eigen::AngleAxisd(0.005 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized()));
    const Eigen::Quaterniond r = (tilt * p.rotation).normalized();
    s.start.cam_from_world[k] = Rigid3d(r, -(r * (c0 + shrink * (Centre(p) - c0))));
  }
  for (const Vector3d& x : s.points_truth) s.points.push_back(c0 + 0.965 * (x - c0));
  for (const Vector3d& x : s.pattern_truth) s.pattern.push_back(c0 + 0.965 * (x - c0));
  return s;
}

PenalisedFusionProblem ProblemOf(Survey& s, CameraTrack& track) {
  PenalisedFusionProblem p;
  p.track = &track;
  p.points = &s.points;
  p.observations = &s.observations;
  p.gpr_origin_in_cam = kOriginInCam;
  p.tssms = &s.tssms;
  p.sync = &s.sync;
  p.scans_per_m = 390.0;
  p.fx = p.fy = 554.0;
  return p;
}

// Eq. (10) from the shrunk start track with the sync it gives (3-4 % short
// of the encoder's, kept in `encoder`), as the fusion's first sync is: the
// re-syncs have to move it. The problem points into the survey and the track.
struct FromShortSync {
  Survey s = MakeSurvey(1.0);
  CameraTrack track = s.start;
  PenalisedFusionProblem problem = ProblemOf(s, track);
  FrameSync encoder = s.sync;

  FromShortSync() {
    std::vector<Vector3d> g;
    for (const Rigid3d& p : s.start.cam_from_world) g.push_back(p.Inverse() * kOriginInCam);
    s.sync = SyncFrames(s.tssms, g, 390.0);
  }
  FromShortSync(const FromShortSync&) = delete;
  FromShortSync& operator=(const FromShortSync&) = delete;
};

// The plate size in eq. (10): the plates' pattern points and their spacing.
void WithPlateSize(Survey& s, PenalisedFusionProblem* p) {
  p->use_plate_size = true;
  p->pattern_points = &s.pattern;
  p->pattern_observations = &s.pattern_observations;
  p->pattern_distances = &s.pattern_distances;
}

double WorstCentreError(const CameraTrack& a, const CameraTrack& b) {
  double worst = 0.0;
  for (int k = 0; k < kFrames; ++k)
    worst = std::max(worst, (Centre(a.cam_from_world[k]) - Centre(b.cam_from_world[k])).norm());
  return worst;
}

double SurveyLength(const Survey& s) {
  return (Centre(s.truth.cam_from_world.back()) - Centre(s.truth.cam_from_world.front())).norm();
}

// The paper's plain continuation, on the encoder's own sync.
TEST(SolvePenalisedFusion, ContinuationRecoversTheMetricTrajectory) {
  Survey s = MakeSurvey(1.0);
  CameraTrack track = s.start;
  PenalisedFusionProblem problem = ProblemOf(s, track);
  const double before = WorstCentreError(track, s.truth);
  // Weights that start far too small, so the continuation has to raise them.
  PenalisedFusionOptions options;
  options.alpha0 = 1e-2;
  options.beta0 = 1e-1;
  options.multipliers = false;
  options.max_resync_rounds = 0;
  options.iterations = 6;  // few enough that each step leaves G to the next
  const std::vector<ContinuationStep> steps = SolvePenalisedFusion(problem, options);
  ASSERT_GE(steps.size(), 3u);
  const double after = WorstCentreError(track, s.truth);
  std::printf("worst centre error %.1f mm before, %.3f mm after, %zu steps, max |r_G| %.2e\n",
              1e3 * before, 1e3 * after, steps.size(), steps.back().max_g);
  // G holds each plate-to-plate distance to g_tolerance (relative), so no
  // centre can be further off than that share of the survey's length.
  EXPECT_GT(before, 0.1);
  EXPECT_LT(after, options.g_tolerance * SurveyLength(s));
  EXPECT_LT(steps.back().max_g, options.g_tolerance);
  for (double r : GResiduals(problem)) EXPECT_LT(std::abs(r), options.g_tolerance);
  // The weights grow from step to step, G's faster than F's, and G's
  // residual falls with them.
  for (size_t i = 1; i < steps.size(); ++i) {
    EXPECT_GT(steps[i].beta / steps[i - 1].beta, steps[i].alpha / steps[i - 1].alpha);
    EXPECT_GT(steps[i].alpha, steps[i - 1].alpha);
    EXPECT_LT(steps[i].max_g, steps[i - 1].max_g);
  }
  for (const ContinuationStep& step : steps) EXPECT_FALSE(step.Stalled(options.g_tolerance));
  EXPECT_DOUBLE_EQ(problem.kappa, 1.0);  // held without the plate size
}

// The defaults: G by the method of multipliers, the sync re-derived from the
// track after every step (it starts from the shrunk track's, 3-4 % short).
// G is met at a beta no larger than the plain penalty's from the same start
// with the same re-syncs, and the sync settles on the encoder's.
TEST(SolvePenalisedFusion, MultipliersAndReSyncReachTheSameTrackAtAModerateBeta) {
  FromShortSync plain;
  PenalisedFusionOptions plain_options;
  plain_options.multipliers = false;
  const std::vector<ContinuationStep> plain_steps =
      SolvePenalisedFusion(plain.problem, plain_options);

  FromShortSync run;
  const Survey& s = run.s;
  int calls = 0;
  const PenalisedFusionOptions options;
  const std::vector<ContinuationStep> steps =
      SolvePenalisedFusion(run.problem, options, [&](const ContinuationStep&) { ++calls; });
  const double after = WorstCentreError(run.track, s.truth);
  double sync_off = 0.0;
  for (size_t k = 0; k < run.encoder.scan.size(); ++k)
    sync_off = std::max(sync_off, std::abs(s.sync.scan[k] - run.encoder.scan[k]));
  std::printf(
      "multipliers: %zu steps, beta %.0e (plain: %zu steps, beta %.0e), worst centre "
      "error %.3f mm, sync %.3f scans off the encoder's\n",
      steps.size(), steps.back().beta, plain_steps.size(), plain_steps.back().beta, 1e3 * after,
      sync_off);
  EXPECT_EQ(calls, static_cast<int>(steps.size()));
  EXPECT_LT(steps.back().max_g, options.g_tolerance);
  EXPECT_LT(after, options.g_tolerance * SurveyLength(s));
  EXPECT_LE(steps.back().beta, plain_steps.back().beta);
  EXPECT_GE(steps.back().max_scan_change, 0.0);
  EXPECT_LT(steps.back().max_scan_change, options.resync_tolerance_scans);
  EXPECT_LT(sync_off, 390.0 * options.g_tolerance * SurveyLength(s));
  for (const ContinuationStep& step : steps) EXPECT_FALSE(step.Stalled(options.g_tolerance));
}

// While the re-sync still moves the frames, a step is solved to the loose
// tolerance; from the first step after the sync settles on, to the tight
// one, and the run ends on a tight step. Each solve converges by its own.
TEST(SolvePenalisedFusion, StepsWhileTheSyncMovesAreSolvedLooselyTheLastTightly) {
  FromShortSync run;  // 3-4 % short: the first re-syncs move it
  PenalisedFusionOptions options;
  options.function_tolerance_unsettled = 1e-2;
  const std::vector<ContinuationStep> steps = SolvePenalisedFusion(run.problem, options);
  ASSERT_GE(steps.size(), 2u);
  EXPECT_EQ(steps.front().function_tolerance, options.function_tolerance_unsettled);
  bool settled = false;
  for (const ContinuationStep& step : steps) {
    EXPECT_EQ(step.function_tolerance,
              settled ? options.function_tolerance : options.function_tolerance_unsettled);
    EXPECT_EQ(step.solver, settled ? options.solver : options.solver_unsettled);
    EXPECT_EQ(step.termination, "CONVERGENCE");
    settled = settled || step.max_scan_change < options.resync_tolerance_scans;
  }
  EXPECT_EQ(steps.back().function_tolerance, options.function_tolerance);
  EXPECT_LT(steps.back().max_scan_change, options.resync_tolerance_scans);
  EXPECT_LT(WorstCentreError(run.track, run.s.truth), options.g_tolerance * SurveyLength(run.s));

  // One tolerance for all: every step is solved to it.
  FromShortSync again;
  options.function_tolerance_unsettled = options.function_tolerance;
  for (const ContinuationStep& step : SolvePenalisedFusion(again.problem, options))
    EXPECT_EQ(step.function_tolerance, options.function_tolerance);
}

// Ceres ends a solve on the function tolerance before it takes the candidate
// that met it: with a loose tolerance a step can end where it started without
// any step turned down. That is convergence, not a stall.
TEST(SolvePenalisedFusion, AFirstCandidateWithinTheToleranceIsNoStall) {
  FromShortSync run;
  PenalisedFusionOptions options;
  options.function_tolerance_unsettled = 0.9;
  int unmoved = 0;
  for (const ContinuationStep& step : SolvePenalisedFusion(run.problem, options)) {
    EXPECT_EQ(step.termination, "CONVERGENCE");
    // Unmoved while G, held hard, is still above its tolerance.
    if (step.final_cost < step.initial_cost || step.max_g <= options.g_tolerance) continue;
    ++unmoved;
    EXPECT_EQ(step.rejected_steps, 0);
    EXPECT_FALSE(step.Stalled(options.g_tolerance));
  }
  EXPECT_GT(unmoved, 0);
}

// Every solver, for every step, reaches the same track from the short sync,
// each solve in CONVERGENCE, and the tracks agree within a tenth of G's
// tolerance.
TEST(SolvePenalisedFusion, EachSolverReachesTheSameTrack) {
  std::vector<CameraTrack> tracks;
  for (const char* solver : {"lm_cg", "dogleg_cholesky", "lm_cholesky"}) {
    FromShortSync run;
    PenalisedFusionOptions options;
    options.solver = options.solver_unsettled = solver;
    const std::vector<ContinuationStep> steps = SolvePenalisedFusion(run.problem, options);
    int iterations = 0;
    for (const ContinuationStep& step : steps) {
      EXPECT_EQ(step.termination, "CONVERGENCE") << solver;
      EXPECT_EQ(step.finished_by, "") << solver;
      iterations += step.iterations;
    }
    const double error = WorstCentreError(run.track, run.s.truth);
    std::printf("%s: %zu steps, %d iterations, worst centre error %.3f mm\n", solver, steps.size(),
                iterations, 1e3 * error);
    EXPECT_LT(steps.back().max_g, options.g_tolerance) << solver;
    EXPECT_LT(error, options.g_tolerance * SurveyLength(run.s)) << solver;
    tracks.push_back(run.track);
  }
  const double length = SurveyLength(FromShortSync().s);
  for (size_t i = 1; i < tracks.size(); ++i)
    EXPECT_LT(WorstCentreError(tracks[i], tracks[0]),
              0.1 * PenalisedFusionOptions().g_tolerance * length)
        << i;
}

// With lm_cg no solve is left at the iteration cap: the dogleg finishes it,
// its iterations counted with Levenberg-Marquardt's.
TEST(SolvePenalisedFusion, TheDoglegFinishesASolveThatReachedTheCap) {
  FromShortSync run;
  PenalisedFusionOptions options;
  options.solver = options.solver_unsettled = "lm_cg";
  options.iterations = 2;
  int finished = 0;
  for (const ContinuationStep& step : SolvePenalisedFusion(run.problem, options)) {
    if (step.finished_by.empty()) {
      EXPECT_NE(step.termination, "NO_CONVERGENCE");
      EXPECT_LE(step.iterations, options.iterations + 1);
      continue;
    }
    ++finished;
    EXPECT_EQ(step.finished_by, "dogleg_cholesky");
    EXPECT_GT(step.iterations, options.iterations + 1);
  }
  EXPECT_GT(finished, 0);
}

// A solve that ends at its initial cost with G above its tolerance stalled
// (fusion.json says so and warns); one that met the tolerance did not.
TEST(SolvePenalisedFusion, AStepWithoutProgressWhileGIsOffIsAStall) {
  ContinuationStep step;
  step.beta = 1e6;
  step.initial_cost = step.final_cost = 5.0;
  step.max_g = 0.12;
  step.rejected_steps = 3;
  EXPECT_TRUE(step.Stalled(1e-3));
  // No step turned down: the first candidate was within the function tolerance.
  step.rejected_steps = 0;
  EXPECT_FALSE(step.Stalled(1e-3));
  step.rejected_steps = 3;
  step.max_g = 5e-4;
  EXPECT_FALSE(step.Stalled(1e-3));
  step.max_g = 0.12;
  step.final_cost = 4.0;
  EXPECT_FALSE(step.Stalled(1e-3));
  // G weighed by its noise asks for no tolerance: a settled step is no stall.
  step.beta = 0.0;
  step.final_cost = 5.0;
  EXPECT_FALSE(step.Stalled(1e-3));
}

TEST(SolvePenalisedFusion, PlateSizeMakesTheEncoderScaleObservable) {
  Survey s = MakeSurvey(1.03);
  CameraTrack track = s.start;
  PenalisedFusionProblem problem = ProblemOf(s, track);
  WithPlateSize(s, &problem);
  SolvePenalisedFusion(problem, PenalisedFusionOptions{});
  std::printf("kappa %.5f, worst centre error %.3f mm\n", problem.kappa,
              1e3 * WorstCentreError(track, s.truth));
  EXPECT_NEAR(problem.kappa, 1.03, 0.002);
  EXPECT_LT(WorstCentreError(track, s.truth), 3e-3);
}

// With the plate size the camera measures metres, and a slip of the wheel
// between two TSSMs is the encoder's error, not the track's: G weighed by
// the encoder's noise leaves the track where the camera puts it, G held
// hard stretches the track by the slip.
TEST(SolvePenalisedFusion, WithThePlateSizeASlipStaysInTheEncoder) {
  const auto solve = [](bool measured) {
    Survey s = MakeSurvey(1.03);
    // 2 cm over-counted between the second and third TSSM (x 1.6 and 2.5 m).
    constexpr double kSlip = 0.02;
    for (size_t p = 2; p < s.tssms.size(); ++p) {
      s.tssms[p].l_m += kSlip;
      s.tssms[p].scan = 390.0 * s.tssms[p].l_m;
    }
    for (int k = 0; k < kFrames; ++k) {
      if (Centre(s.truth.cam_from_world[k]).x() < 2.0) continue;
      s.sync.l_m[k] += kSlip;
      s.sync.scan[k] = 390.0 * s.sync.l_m[k];
    }
    CameraTrack track = s.start;
    PenalisedFusionProblem problem = ProblemOf(s, track);
    WithPlateSize(s, &problem);
    problem.edge_sigma_m = 0.001;
    problem.encoder_walk_sigma_m_per_sqrt_m = 0.003;
    PenalisedFusionOptions options;
    options.measured_g = measured;
    const std::vector<ContinuationStep> steps = SolvePenalisedFusion(problem, options);
    EXPECT_EQ(steps.back().beta == 0.0, measured);
    return WorstCentreError(track, s.truth);
  };
  const double hard = solve(false), measured = solve(true);
  std::printf("worst centre error: G hard %.2f mm, G measured %.2f mm\n", 1e3 * hard,
              1e3 * measured);
  EXPECT_GT(hard, 0.01);  // most of the slip went into the track
  EXPECT_LT(measured, 0.004);
  EXPECT_LT(measured, hard / 3.0);
}

// Without the plate size G is held hard while the encoder's walk is small,
// and weighed by its noise once the walk is above measured_g_walk_sigma.
TEST(SolvePenalisedFusion, WithoutThePlateSizeANoisyEncoderIsWeighedNotHeld) {
  const auto measured = [](double walk) {
    Survey s = MakeSurvey(1.0);
    CameraTrack track = s.start;
    PenalisedFusionProblem problem = ProblemOf(s, track);
    problem.edge_sigma_m = 0.001;
    problem.encoder_walk_sigma_m_per_sqrt_m = walk;
    const PenalisedFusionOptions options;
    const std::vector<ContinuationStep> steps = SolvePenalisedFusion(problem, options);
    return steps.back().beta == 0.0;
  };
  const double threshold = PenalisedFusionOptions{}.measured_g_walk_sigma;
  EXPECT_FALSE(measured(0.5 * threshold));
  EXPECT_TRUE(measured(2.0 * threshold));
}

// Weighed by its noise, G alone sets the map's scale (C is blind to it), and
// it is a small share of the cost. From the short sync, the re-syncs have to
// stretch the track 3-4 % to the encoder's: a growing or large weight on F
// (whose increments each re-sync takes from the track just solved) or a
// tolerance relative to the whole cost would stop them short.
TEST(SolvePenalisedFusion, WeighedByItsNoiseGStretchesTheTrackToTheEncoder) {
  const auto worst = [](double alpha_measured) {
    FromShortSync run;
    run.problem.edge_sigma_m = 0.001;
    run.problem.encoder_walk_sigma_m_per_sqrt_m = 0.05;  // far above measured_g_walk_sigma
    PenalisedFusionOptions options;
    options.alpha_measured = alpha_measured;
    const std::vector<ContinuationStep> steps = SolvePenalisedFusion(run.problem, options);
    EXPECT_EQ(steps.back().beta, 0.0);  // measured
    for (const ContinuationStep& step : steps) EXPECT_EQ(step.alpha, alpha_measured);
    return WorstCentreError(run.track, run.s.truth);
  };
  const double weak = worst(PenalisedFusionOptions{}.alpha_measured), stiff = worst(1e4);
  std::printf("worst centre error: alpha_measured 1 %.2f mm, 1e4 %.2f mm\n", 1e3 * weak,
              1e3 * stiff);
  EXPECT_LT(weak, 0.002);
  EXPECT_GT(stiff, 5.0 * weak);
}

// G's terms follow the TSSMs the refresh re-finds after each solve: from a
// first TSSM placed a frame (10 cm) early, the refresh's true crossing gives
// the true track; without a refresh G holds the track to the wrong span.
TEST(SolvePenalisedFusion, GFollowsTheTssmsTheRefreshFinds) {
  const auto worst = [](bool refresh) {
    Survey s = MakeSurvey(1.0);
    const std::vector<Tssm> truth = s.tssms;
    s.tssms[0].crossing.k -= 1;
    CameraTrack track = s.start;
    PenalisedFusionProblem problem = ProblemOf(s, track);
    int refreshes = 0;
    if (refresh) problem.refresh_tssms = [&] { s.tssms = truth, ++refreshes; };
    const std::vector<ContinuationStep> steps =
        SolvePenalisedFusion(problem, PenalisedFusionOptions{});
    EXPECT_EQ(refreshes, refresh ? static_cast<int>(steps.size()) : 0);
    return WorstCentreError(track, s.truth);
  };
  const double followed = worst(true), stale = worst(false);
  std::printf("worst centre error: G following the TSSMs %.2f mm, stale %.2f mm\n", 1e3 * followed,
              1e3 * stale);
  EXPECT_LT(followed, PenalisedFusionOptions{}.g_tolerance * 4.0);
  EXPECT_GT(stale, 0.02);
}

// A U-turn's travel between two TSSMs is turn travel (within the windows
// that reach into it), a pass's wander is not.
TEST(TravelInTurns, FindsTheUTurnAndNotTheWander) {
  // 4 m out with a 2.5 cm wander at 1.2 m, a U-turn of 0.5 m radius, 4 m back.
  std::vector<Vector3d> g;
  std::vector<double> l;
  const double step = 0.01;
  for (double x = 0.0; x < 4.0; x += step)
    g.push_back({x, 0.025 * std::sin(2 * M_PI * x / 1.2), 0});
  const size_t turn_begin = g.size();
  for (double a = 0.0; a < M_PI; a += step / 0.5)
    g.push_back({4.0 + 0.5 * std::sin(a), 0.5 - 0.5 * std::cos(a), 0});
  const size_t turn_end = g.size();
  for (double x = 4.0; x > 0.0; x -= step) g.push_back({x, 1.0, 0});
  l.push_back(0.0);
  for (size_t k = 1; k < g.size(); ++k) l.push_back(l.back() + (g[k] - g[k - 1]).norm());
  // TSSMs: two on the way out, one a metre before the turn and one a metre
  // after it (beyond the windows' reach), one on the way back.
  std::vector<Tssm> tssms(5);
  const int at[5] = {50, 250, 300, static_cast<int>(turn_end) + 100,
                     static_cast<int>(g.size()) - 60};
  for (int i = 0; i < 5; ++i) tssms[i].crossing.k = at[i];
  const PenalisedFusionOptions o;
  const std::vector<double> turn = TravelInTurns(tssms, g, l, o.turn_window_m, o.turn_heading_rad);
  ASSERT_EQ(turn.size(), 5u);
  const double arc = l[turn_end - 1] - l[turn_begin];
  EXPECT_EQ(turn[0], 0.0);
  EXPECT_EQ(turn[1], 0.0);  // the wander
  EXPECT_EQ(turn[2], 0.0);
  EXPECT_GT(turn[3], arc);  // the arc and the windows' reach into the straights
  EXPECT_LT(turn[3], arc + 2.0 * o.turn_window_m);
  EXPECT_EQ(turn[4], 0.0);
  // The turns' walk over the turn travel, the straights' over the rest.
  EXPECT_DOUBLE_EQ(EncoderWalkVariance(0.01, 0.03, 5.0, 2.0),
                   0.01 * 0.01 * 3.0 + 0.03 * 0.03 * 2.0);
  EXPECT_DOUBLE_EQ(EncoderWalkVariance(0.01, 0.0, 5.0, 2.0), 0.01 * 0.01 * 5.0);
}

TEST(SolvePenalisedFusion, WithoutThePlateSizeAWrongEncoderScaleStays) {
  // The same encoder, no plate size: the map follows the encoder, 3 % long.
  Survey s = MakeSurvey(1.03);
  CameraTrack track = s.start;
  PenalisedFusionProblem problem = ProblemOf(s, track);
  SolvePenalisedFusion(problem, PenalisedFusionOptions{});
  const double last =
      (Centre(track.cam_from_world.back()) - Centre(track.cam_from_world.front())).norm();
  const double truth =
      (Centre(s.truth.cam_from_world.back()) - Centre(s.truth.cam_from_world.front())).norm();
  EXPECT_NEAR(last / truth, 1.03, 0.002);
}

}  // namespace
}  // namespace trisense::core
