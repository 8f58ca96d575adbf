#include "core/optimize/fusion_optimizer.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/io/check.h"
#include "core/optimize/fusion_costs.h"
#include "core/vo/reprojection_error.h"

namespace trisense::core {

namespace {

// The parameter blocks of the reduced system (the poses in frame order,
// then kappa, then the plate pattern points) in one allocation. Ceres orders
// the blocks of an ordering group by address; one buffer makes that order,
// and with it every rounding of the solve, the same in every run, wherever
// the allocator happens to put things.
class PoseBlocks {
 public:
  PoseBlocks(const CameraTrack& track, double kappa,
             const std::vector<Eigen::Vector3d>* pattern = nullptr)
      : frames_(static_cast<int>(track.cam_from_world.size())),
        v_(7 * frames_ + 1 + (pattern ? 3 * pattern->size() : 0)) {
    for (int k = 0; k < frames_; ++k) {
      const Rigid3d& p = track.cam_from_world[k];
      const double qt[7] = {p.rotation.x(),    p.rotation.y(),    p.rotation.z(),   p.rotation.w(),
                            p.translation.x(), p.translation.y(), p.translation.z()};
      std::copy(qt, qt + 7, pose(k));
    }
    *this->kappa() = kappa;
    for (size_t i = 0; pattern && i < pattern->size(); ++i)
      std::copy((*pattern)[i].data(), (*pattern)[i].data() + 3, this->pattern(static_cast<int>(i)));
  }
  int frames() const { return frames_; }
  double* pose(int k) { return &v_[7 * k]; }  // qx qy qz qw tx ty tz of cam_from_world
  const double* pose(int k) const { return &v_[7 * k]; }
  double* kappa() { return &v_[7 * frames_]; }
  double* pattern(int i) { return &v_[7 * frames_ + 1 + 3 * i]; }
  Rigid3d CamFromWorld(int k) const {
    const double* a = pose(k);
    return Rigid3d(Eigen::Quaterniond(a[3], a[0], a[1], a[2]), Eigen::Vector3d(a[4], a[5], a[6]));
  }

 private:
  int frames_;
  std::vector<double> v_;
};

// The G terms' frames: TSSM pair (a, b) spans track indices k_a .. k_b + 1.
bool Span(const Tssm& a, const Tssm& b, int frames, int* first, int* count) {
  *first = a.crossing.k;
  const int last = std::min(frames - 1, b.crossing.k + 1);
  *count = last - *first + 1;
  return *count >= 2 && b.l_m > a.l_m;
}

double GResidual(const PoseBlocks& blocks, const Eigen::Vector3d& origin, const Tssm& a,
                 const Tssm& b, double kappa) {
  int first = 0, count = 0;
  if (!Span(a, b, blocks.frames(), &first, &count)) return 0.0;
  const EdgeDistanceCost cost(origin, count, a.crossing.fraction, b.crossing.fraction,
                              b.l_m - a.l_m);
  std::vector<const double*> p;
  for (int i = 0; i < count; ++i) p.push_back(blocks.pose(first + i));
  p.push_back(&kappa);
  double r = 0.0;
  cost.Evaluate(p.data(), &r, nullptr);
  return r;
}

// The variance of G's relative residual p (TSSMs p-1 and p): both TSSMs'
// edge localisation and the wheel's random walk between them.
double GRelativeVariance(const PenalisedFusionProblem& pr, size_t p) {
  const double dl = (*pr.tssms)[p].l_m - (*pr.tssms)[p - 1].l_m;
  const double turn = p < pr.turn_m.size() ? pr.turn_m[p] : 0.0;
  return (2.0 * pr.edge_sigma_m * pr.edge_sigma_m +
          EncoderWalkVariance(pr.encoder_walk_sigma_m_per_sqrt_m,
                              pr.encoder_turn_walk_sigma_m_per_sqrt_m, dl, turn)) /
         (dl * dl);
}

}  // namespace

double EncoderWalkVariance(double walk, double turn_walk, double travel_m, double turn_m) {
  const double w_turn = turn_walk > 0.0 ? turn_walk : walk;
  const double turn = std::clamp(turn_m, 0.0, std::max(0.0, travel_m));
  return walk * walk * (travel_m - turn) + w_turn * w_turn * turn;
}

std::vector<double> TravelInTurns(const std::vector<Tssm>& tssms,
                                  const std::vector<Eigen::Vector3d>& g,
                                  const std::vector<double>& l_m, double window_m,
                                  double heading_rad) {
  const int n = static_cast<int>(std::min(g.size(), l_m.size()));
  std::vector<char> turning(n, 0);
  // a: the last frame at least window_m of travel before k; b: the first at
  // least window_m after (both move forward with k: the readings never fall).
  int a = -1, b = 0;
  for (int k = 0; k < n; ++k) {
    while (a + 1 < k && l_m[a + 1] <= l_m[k] - window_m) ++a;
    b = std::max(b, k);
    while (b < n && l_m[b] < l_m[k] + window_m) ++b;
    if (a < 0 || b >= n) continue;
    const Eigen::Vector3d u = g[k] - g[a], v = g[b] - g[k];
    const double angle = std::atan2(u.cross(v).norm(), u.dot(v));
    turning[k] = angle > heading_rad;
  }
  std::vector<double> out(tssms.size(), 0.0);
  for (size_t p = 1; p < tssms.size(); ++p) {
    const int first = tssms[p - 1].crossing.k, last = std::min(n - 1, tssms[p].crossing.k);
    for (int k = std::max(1, first + 1); k <= last; ++k) {
      if (turning[k]) out[p] += l_m[k] - l_m[k - 1];
    }
  }
  return out;
}

GChiSquare GNoiseChiSquare(const PenalisedFusionProblem& problem) {
  const PoseBlocks blocks(*problem.track, problem.kappa);
  const std::vector<Tssm>& tssms = *problem.tssms;
  GChiSquare out;
  for (size_t p = 1; p < tssms.size(); ++p) {
    int first = 0, count = 0;
    if (!Span(tssms[p - 1], tssms[p], blocks.frames(), &first, &count)) continue;
    const double variance = GRelativeVariance(problem, p);
    if (!(variance > 0.0)) continue;
    const double r =
        GResidual(blocks, problem.gpr_origin_in_cam, tssms[p - 1], tssms[p], problem.kappa);
    out.chi2 += r * r / variance;
    ++out.pairs;
  }
  return out;
}

std::vector<double> GResiduals(const PenalisedFusionProblem& problem) {
  const PoseBlocks blocks(*problem.track, problem.kappa);
  std::vector<double> out;
  for (size_t p = 1; p < problem.tssms->size(); ++p) {
    out.push_back(GResidual(blocks, problem.gpr_origin_in_cam, (*problem.tssms)[p - 1],
                            (*problem.tssms)[p], problem.kappa));
  }
  return out;
}

namespace {

// Eq. (10) as one Ceres problem over PoseBlocks' parameters, built term by
// term; the weights alpha and beta are scaled losses the schedule resets,
// F's increments and G's shifts are read through pointers at every
// evaluation, so neither a re-sync nor a multiplier update rebuilds it.
class PenalisedProblem {
 public:
  PenalisedProblem(PenalisedFusionProblem& pr, const PenalisedFusionOptions& o)
      : pr_(pr),
        o_(o),
        n_(static_cast<int>(pr.track->cam_from_world.size())),
        blocks_(*pr.track, pr.kappa, pr.use_plate_size ? pr.pattern_points : nullptr),
        problem_(ProblemOptions()),
        huber_(std::sqrt(kChi2Of2Dof95)),
        f_loss_(new ceres::ScaledLoss(nullptr, o.alpha0, ceres::TAKE_OWNERSHIP),
                ceres::TAKE_OWNERSHIP),
        g_loss_(new ceres::ScaledLoss(nullptr, o.beta0, ceres::TAKE_OWNERSHIP),
                ceres::TAKE_OWNERSHIP),
        pattern_loss_(nullptr, o.pattern_weight, ceres::DO_NOT_TAKE_OWNERSHIP),
        increment_(n_, 0.0) {
    const bool kappa_free =
        pr.use_plate_size && pr.pattern_distances && !pr.pattern_distances->empty();
    measured_ = (kappa_free ? o.measured_g
                            : pr.encoder_walk_sigma_m_per_sqrt_m > o.measured_g_walk_sigma) &&
                (pr.edge_sigma_m > 0.0 || pr.encoder_walk_sigma_m_per_sqrt_m > 0.0);
    if (pr.g_shift.size() != pr.tssms->size()) pr.g_shift.assign(pr.tssms->size(), 0.0);
    AddReprojections();
    AddEncoderIncrements();
    AddEdgeDistances();
    if (kappa_free) AddPlateSize();
    if (problem_.HasParameterBlock(kappa()) && !kappa_free)
      problem_.SetParameterBlockConstant(kappa());
    for (int k = 0; k < n_; ++k) {
      if (problem_.HasParameterBlock(blocks_.pose(k)))
        problem_.SetManifold(blocks_.pose(k), new PoseManifold);
    }
    // The first frame is the world frame.
    if (problem_.HasParameterBlock(blocks_.pose(0)))
      problem_.SetParameterBlockConstant(blocks_.pose(0));
  }

  bool measured() const { return measured_; }
  double* kappa() { return blocks_.kappa(); }

  // One solve at the weights (alpha, beta; beta unused when G is measured),
  // its report, and the track written back.
  ContinuationStep Solve(double alpha, double beta, double function_tolerance,
                         const std::string& solver) {
    f_loss_.Reset(new ceres::ScaledLoss(nullptr, alpha, ceres::TAKE_OWNERSHIP),
                  ceres::TAKE_OWNERSHIP);
    if (!measured_)
      g_loss_.Reset(new ceres::ScaledLoss(nullptr, beta, ceres::TAKE_OWNERSHIP),
                    ceres::TAKE_OWNERSHIP);
    ContinuationStep step;
    step.solver = solver;
    step.alpha = alpha;
    step.beta = measured_ ? 0.0 : beta;
    // C cannot see the map's scale, which only F and G (and the plate size)
    // set. Weighed by its noise, G's share of the cost is small (on
    // paper_bridge at 5x the slips about 7 of 1780, the rest C's), and a
    // change relative to the whole cost would end the solve before the scale
    // moved: measured, the tolerance is relative to the share of the terms
    // other than C.
    const double tolerance =
        measured_ ? function_tolerance * ShareBesidesReprojections() : function_tolerance;
    step.function_tolerance = tolerance;
    ceres::Solver::Summary summary;
    ceres::Solve(SolverOptions(tolerance, solver), &problem_, &summary);
    step.initial_cost = summary.initial_cost;
    Count(summary, &step);
    // Levenberg-Marquardt can crawl where G is stiff (beta at its largest
    // right after a re-sync moved the frames): the dogleg's direct steps
    // finish such a solve from where it stopped.
    if (solver == "lm_cg" && summary.termination_type == ceres::NO_CONVERGENCE) {
      step.finished_by = "dogleg_cholesky";
      ceres::Solve(SolverOptions(tolerance, step.finished_by), &problem_, &summary);
      Count(summary, &step);
    }
    step.relative_terms = relative_terms_;
    step.final_cost = summary.final_cost;
    step.kappa = *kappa();
    step.termination = ceres::TerminationTypeToString(summary.termination_type);
    step.max_g = MaxG();
    step.rms_f = RmsF();
    for (int k = 0; k < n_; ++k) pr_.track->cam_from_world[k] = blocks_.CamFromWorld(k);
    return step;
  }

  // A solve's iterations and rejected candidates, added to the step's.
  static void Count(const ceres::Solver::Summary& summary, ContinuationStep* step) {
    step->iterations += static_cast<int>(summary.iterations.size());
    // Iteration 0 is the start; a candidate that ends the solve on the
    // function tolerance is not listed.
    for (size_t i = 1; i < summary.iterations.size(); ++i)
      step->rejected_steps += !summary.iterations[i].step_is_successful;
  }

  // Re-sync: the frames' encoder readings from the track just solved (in
  // true metres once kappa is estimated, the encoder's in kappa's), and F's
  // increments with them. Returns the largest scan a frame moved.
  double ReSync() {
    std::vector<Eigen::Vector3d> g(n_);
    for (int k = 0; k < n_; ++k) g[k] = GprOriginOf(blocks_.pose(k), pr_.gpr_origin_in_cam);
    FrameSync next = SyncFrames(*pr_.tssms, g, pr_.scans_per_m, *kappa());
    double moved = 0.0;
    for (int k = 0; k < n_; ++k)
      moved = std::max(moved, std::abs(next.scan[k] - pr_.sync->scan[k]));
    *pr_.sync = std::move(next);
    TakeSync();
    return moved;
  }

  // The share of the cost that is not C's, at the current parameters.
  double ShareBesidesReprojections() {
    double total = 0.0, c = 0.0;
    problem_.Evaluate(ceres::Problem::EvaluateOptions(), &total, nullptr, nullptr, nullptr);
    ceres::Problem::EvaluateOptions only_c;
    only_c.residual_blocks = c_terms_;
    problem_.Evaluate(only_c, &c, nullptr, nullptr, nullptr);
    return total > 0.0 ? std::clamp((total - c) / total, 1e-6, 1.0) : 1.0;
  }

  // The TSSMs re-found on the track just solved (the caller's refresh): G's
  // terms are rebuilt between their crossings. True when any crossing moved.
  bool FollowTssms() {
    if (!pr_.refresh_tssms) return false;
    std::vector<std::pair<int, double>> before;
    for (const Tssm& t : *pr_.tssms) before.emplace_back(t.crossing.k, t.crossing.fraction);
    pr_.refresh_tssms();
    bool moved = false;
    for (size_t i = 0; i < before.size(); ++i) {
      const Tssm& t = (*pr_.tssms)[i];
      moved = moved || before[i] != std::make_pair(t.crossing.k, t.crossing.fraction);
    }
    if (moved) AddEdgeDistances();
    return moved;
  }

  // The largest |r_G| of the current parameters.
  double MaxG() {
    double g = 0.0;
    for (size_t p = 1; p < pr_.tssms->size(); ++p) g = std::max(g, std::abs(G(p)));
    return g;
  }

  // The method of multipliers: each G residual's shift grows by where it ended.
  void ShiftG() {
    const std::vector<Tssm>& tssms = *pr_.tssms;
    for (size_t p = 1; p < tssms.size(); ++p) pr_.g_shift[p] += G(p);
  }

  // Written back: kappa and the plate pattern points.
  void Finish() {
    pr_.kappa = *kappa();
    if (pr_.use_plate_size && pr_.pattern_points) {
      for (size_t i = 0; i < pr_.pattern_points->size(); ++i) {
        const double* x = blocks_.pattern(static_cast<int>(i));
        (*pr_.pattern_points)[i] = Eigen::Vector3d(x[0], x[1], x[2]);
      }
    }
  }

 private:
  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return po;
  }

  bool Usable(const TrackObservation& ob) const {
    return seen_[ob.point] >= 2 && (*pr_.points)[ob.point].allFinite();
  }

  // C: every frame's reprojections (points seen at least twice), and the
  // between-frame term where a frame has too few of them to hold its pose.
  void AddReprojections() {
    seen_.assign(pr_.points->size(), 0);
    for (const TrackObservation& ob : *pr_.observations) ++seen_[ob.point];
    std::vector<int> reprojections(n_, 0);
    for (const TrackObservation& ob : *pr_.observations) {
      if (!Usable(ob)) continue;
      c_terms_.push_back(problem_.AddResidualBlock(
          ReprojectionError::Create(ob.normalized, pr_.fx, pr_.fy, ob.sigma_px), &huber_,
          blocks_.pose(ob.track), (*pr_.points)[ob.point].data()));
      ++reprojections[ob.track];
    }
    const CameraTrack& track = *pr_.track;
    for (int k = 1; k < n_; ++k) {
      // Two maps that never merged share no points: across their border
      // only this term holds the one to the other.
      const bool border = !track.map.empty() && track.map[k] != track.map[k - 1];
      if (!border && reprojections[k - 1] >= o_.min_observations &&
          reprojections[k] >= o_.min_observations)
        continue;
      const Rigid3d b_from_a = track.cam_from_world[k] * track.cam_from_world[k - 1].Inverse();
      problem_.AddResidualBlock(
          RelativePoseCost::Create(b_from_a.rotation, b_from_a.translation, o_.relative_sigma_rad,
                                   o_.relative_sigma_direction, o_.relative_sigma_length),
          nullptr, blocks_.pose(k - 1), blocks_.pose(k));
      ++relative_terms_;
    }
  }

  // F: consecutive frames, their increments from the sync (moved by each re-sync).
  void AddEncoderIncrements() {
    TakeSync();
    for (int k = 1; k < n_; ++k) {
      problem_.AddResidualBlock(EncoderIncrementCost::Create(pr_.gpr_origin_in_cam, &increment_[k]),
                                &f_loss_, blocks_.pose(k - 1), blocks_.pose(k), kappa());
    }
  }

  void TakeSync() {
    for (int k = 1; k < n_; ++k) increment_[k] = pr_.sync->l_m[k] - pr_.sync->l_m[k - 1];
  }

  // G: consecutive TSSMs, held hard (beta's continuation and the
  // multipliers' shifts) or weighed by the encoder's noise, between the
  // TSSMs' crossings as they are now.
  void AddEdgeDistances() {
    const std::vector<Tssm>& tssms = *pr_.tssms;
    for (ceres::ResidualBlockId id : g_terms_) problem_.RemoveResidualBlock(id);
    g_terms_.clear();
    g_noise_.clear();
    for (size_t p = 1; p < tssms.size(); ++p) {
      int first = 0, count = 0;
      if (!Span(tssms[p - 1], tssms[p], n_, &first, &count)) continue;
      std::vector<double*> blocks_of;
      for (int i = 0; i < count; ++i) blocks_of.push_back(blocks_.pose(first + i));
      blocks_of.push_back(kappa());
      const double dl = tssms[p].l_m - tssms[p - 1].l_m;
      ceres::LossFunction* loss = &g_loss_;
      if (measured_) {
        g_noise_.push_back(std::make_unique<ceres::ScaledLoss>(
            nullptr, 1.0 / GRelativeVariance(pr_, p), ceres::TAKE_OWNERSHIP));
        loss = g_noise_.back().get();
      }
      g_terms_.push_back(problem_.AddResidualBlock(
          EdgeDistanceCost::Create(pr_.gpr_origin_in_cam, count, tssms[p - 1].crossing.fraction,
                                   tssms[p].crossing.fraction, dl,
                                   measured_ ? nullptr : &pr_.g_shift[p]),
          loss, blocks_of));
    }
  }

  // Plate size: the pattern points' reprojections and their known spacing.
  void AddPlateSize() {
    for (const TrackObservation& ob : *pr_.pattern_observations) {
      problem_.AddResidualBlock(
          ReprojectionError::Create(ob.normalized, pr_.fx, pr_.fy, ob.sigma_px), &huber_,
          blocks_.pose(ob.track), blocks_.pattern(ob.point));
    }
    for (const PatternDistance& d : *pr_.pattern_distances) {
      problem_.AddResidualBlock(PatternDistanceCost::Create(d.distance_m), &pattern_loss_,
                                blocks_.pattern(d.a), blocks_.pattern(d.b));
    }
  }

  ceres::Solver::Options SolverOptions(double function_tolerance, const std::string& solver) {
    ceres::Solver::Options so;
    // Eliminate only the map points (their residuals are all 2-dimensional
    // reprojections of one pose and one point, Ceres's fast Schur case);
    // poses, kappa and the plate pattern points stay in the reduced system,
    // in the order of PoseBlocks' buffer.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (Eigen::Vector3d& x : *pr_.points) {
      if (problem_.HasParameterBlock(x.data())) ordering->AddElementToGroup(x.data(), 0);
    }
    const auto keep = [&](double* block) {
      if (problem_.HasParameterBlock(block)) ordering->AddElementToGroup(block, 1);
    };
    for (int k = 0; k < n_; ++k) keep(blocks_.pose(k));
    keep(kappa());
    if (pr_.use_plate_size && pr_.pattern_points) {
      for (size_t i = 0; i < pr_.pattern_points->size(); ++i)
        keep(blocks_.pattern(static_cast<int>(i)));
    }
    so.linear_solver_ordering = ordering;
    if (solver == "lm_cg") {
      so.linear_solver_type = ceres::ITERATIVE_SCHUR;
      so.preconditioner_type = ceres::SCHUR_JACOBI;
      so.eta = o_.cg_tolerance;
    } else {
      so.linear_solver_type = ceres::SPARSE_SCHUR;
    }
    so.max_num_iterations = o_.iterations;
    so.function_tolerance = function_tolerance;
    so.trust_region_strategy_type =
        solver == "dogleg_cholesky" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    return so;
  }

  double G(size_t p) {
    const std::vector<Tssm>& tssms = *pr_.tssms;
    return GResidual(blocks_, pr_.gpr_origin_in_cam, tssms[p - 1], tssms[p], *kappa());
  }

  double RmsF() {
    double f2 = 0.0;
    int nf = 0;
    for (int k = 1; k < n_; ++k) {
      if (increment_[k] < EncoderIncrementCost::kStanding) continue;
      const EncoderIncrementCost cost(pr_.gpr_origin_in_cam, &increment_[k]);
      double r = 0.0;
      cost(blocks_.pose(k - 1), blocks_.pose(k), kappa(), &r);
      f2 += r * r;
      ++nf;
    }
    return nf ? std::sqrt(f2 / nf) : 0.0;
  }

  PenalisedFusionProblem& pr_;
  const PenalisedFusionOptions& o_;
  int n_;
  PoseBlocks blocks_;
  ceres::Problem problem_;
  ceres::HuberLoss huber_;
  ceres::LossFunctionWrapper f_loss_, g_loss_;
  ceres::ScaledLoss pattern_loss_;
  std::vector<std::unique_ptr<ceres::LossFunction>> g_noise_;  // measured: one weight per G
  std::vector<ceres::ResidualBlockId> c_terms_, g_terms_;
  std::vector<double> increment_;  // F's, from the sync
  std::vector<int> seen_;          // observations per map point
  int relative_terms_ = 0;
  bool measured_ = false;
};

}  // namespace

std::vector<ContinuationStep> SolvePenalisedFusion(PenalisedFusionProblem& pr,
                                                   const PenalisedFusionOptions& o,
                                                   const StepFn& on_step) {
  TS_CHECK(pr.fx > 0.0 && pr.fy > 0.0)
      << "PenalisedFusionProblem without the camera's focal lengths";
  std::vector<ContinuationStep> steps;
  PenalisedProblem problem(pr, o);
  // Weighed by its noise, G is no constraint to approach: F keeps one weight.
  double alpha = problem.measured() ? o.alpha_measured : o.alpha0, beta = o.beta0;
  double last_g = problem.MaxG();
  // Until the association settles, the next re-sync moves the optimum of a
  // step anyway: such a step is solved to the looser tolerance (an inexact
  // subproblem, as in Nocedal & Wright's algorithm 17.4), and the run ends
  // only on a step solved to the tight one.
  const double loose = std::max(o.function_tolerance, o.function_tolerance_unsettled);
  bool tight = loose == o.function_tolerance || o.max_resync_rounds == 0;
  for (int step_index = 1;; ++step_index) {
    const auto start = std::chrono::steady_clock::now();
    ContinuationStep step = tight ? problem.Solve(alpha, beta, o.function_tolerance, o.solver)
                                  : problem.Solve(alpha, beta, loose, o.solver_unsettled);
    if (problem.FollowTssms()) step.max_g = problem.MaxG();
    bool settled = true;
    if (step_index <= o.max_resync_rounds) {
      step.max_scan_change = problem.ReSync();
      settled = step.max_scan_change < o.resync_tolerance_scans;
    }
    step.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    steps.push_back(step);
    if (on_step) on_step(step);
    const bool g_done = problem.measured() || step.max_g < o.g_tolerance;
    if ((g_done && settled && tight) || step_index >= o.max_steps) break;
    tight = tight || settled || step_index >= o.max_resync_rounds;
    // Measured, G keeps its weights; held hard, its shifts and weight grow.
    if (!problem.measured() && o.multipliers) {
      problem.ShiftG();
      // The multiplier is 2 beta s: a larger beta keeps it with a smaller shift.
      if (step.max_g >= o.g_tolerance && step.max_g > o.g_progress * last_g && beta < o.beta_max) {
        const double grown = std::min(o.beta_max, beta * o.growth);
        for (double& x : pr.g_shift) x *= beta / grown;
        beta = grown;
      }
    } else if (!problem.measured()) {
      beta = std::min(o.beta_max, beta * o.growth);
    }
    if (!problem.measured()) alpha = std::min(o.alpha_max, alpha * std::sqrt(o.growth));
    last_g = step.max_g;
  }
  problem.Finish();
  return steps;
}

}  // namespace trisense::core
