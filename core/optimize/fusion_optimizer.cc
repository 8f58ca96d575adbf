#include "core/optimize/fusion_optimizer.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <memory>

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
  const EdgeDistanceCost cost(origin, count, a.crossing.fraction, b.crossing.fraction, b.l_m - a.l_m);
  std::vector<const double*> p;
  for (int i = 0; i < count; ++i) p.push_back(blocks.pose(first + i));
  p.push_back(&kappa);
  double r = 0.0;
  cost(p.data(), &r);
  return r;
}

}  // namespace

std::vector<double> GResiduals(const PenalisedFusionProblem& problem) {
  const PoseBlocks blocks(*problem.track, problem.kappa);
  std::vector<double> out;
  for (size_t p = 1; p < problem.tssms->size(); ++p) {
    out.push_back(GResidual(blocks, problem.gpr_origin_in_cam, (*problem.tssms)[p - 1],
                            (*problem.tssms)[p], problem.kappa));
  }
  return out;
}

std::vector<ContinuationStep> SolvePenalisedFusion(PenalisedFusionProblem& pr,
                                                   const PenalisedFusionOptions& o,
                                                   const StepFn& on_step) {
  std::vector<ContinuationStep> steps;
  CameraTrack& track = *pr.track;
  const int n = static_cast<int>(track.cam_from_world.size());
  PoseBlocks blocks(track, pr.kappa, pr.use_plate_size ? pr.pattern_points : nullptr);
  double& kappa = *blocks.kappa();

  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss huber(std::sqrt(kChi2Of2Dof95));
  // C: every frame's reprojections (points seen at least twice).
  std::vector<int> seen(pr.points->size(), 0);
  for (const TrackObservation& ob : *pr.observations) ++seen[ob.point];
  for (const TrackObservation& ob : *pr.observations) {
    if (seen[ob.point] < 2 || !(*pr.points)[ob.point].allFinite()) continue;
    problem.AddResidualBlock(ReprojectionError::Create(ob.normalized, pr.fx, pr.fy, ob.sigma_px),
                             &huber, blocks.pose(ob.track), (*pr.points)[ob.point].data());
  }
  // Between-frame terms where a frame has too few reprojections to hold its pose.
  std::vector<int> reprojections(n, 0);
  for (const TrackObservation& ob : *pr.observations) {
    if (seen[ob.point] >= 2 && (*pr.points)[ob.point].allFinite()) ++reprojections[ob.track];
  }
  int relative_terms = 0;
  for (int k = 1; k < n; ++k) {
    if (reprojections[k - 1] >= o.min_observations && reprojections[k] >= o.min_observations)
      continue;
    const Rigid3d b_from_a = track.cam_from_world[k] * track.cam_from_world[k - 1].Inverse();
    problem.AddResidualBlock(
        RelativePoseCost::Create(b_from_a.rotation, b_from_a.translation, o.relative_sigma_rad,
                                 o.relative_sigma_direction, o.relative_sigma_length),
        nullptr, blocks.pose(k - 1), blocks.pose(k));
    ++relative_terms;
  }
  // F: consecutive frames, their increments from the sync (moved by each re-sync).
  ceres::LossFunctionWrapper f_loss(new ceres::ScaledLoss(nullptr, o.alpha0, ceres::TAKE_OWNERSHIP),
                                    ceres::TAKE_OWNERSHIP);
  std::vector<double> increment(n, 0.0);
  const auto take_sync = [&] {
    for (int k = 1; k < n; ++k) increment[k] = pr.sync->l_m[k] - pr.sync->l_m[k - 1];
  };
  take_sync();
  for (int k = 1; k < n; ++k) {
    problem.AddResidualBlock(EncoderIncrementCost::Create(pr.gpr_origin_in_cam, &increment[k]),
                             &f_loss, blocks.pose(k - 1), blocks.pose(k), &kappa);
  }
  // G: consecutive TSSMs, held hard (beta's continuation and the
  // multipliers' shifts) or, once the camera measures metres, weighed by the
  // encoder's noise.
  const bool kappa_free = pr.use_plate_size && pr.pattern_distances && !pr.pattern_distances->empty();
  const bool measured = (kappa_free ? o.measured_g : o.measured_g_without_plate_size) &&
                        (pr.edge_sigma_m > 0.0 || pr.encoder_walk_sigma_m_per_sqrt_m > 0.0);
  ceres::LossFunctionWrapper g_loss(new ceres::ScaledLoss(nullptr, o.beta0, ceres::TAKE_OWNERSHIP),
                                    ceres::TAKE_OWNERSHIP);
  std::vector<std::unique_ptr<ceres::LossFunction>> g_noise;
  const std::vector<Tssm>& tssms = *pr.tssms;
  std::vector<double>& shift = pr.g_shift;
  if (shift.size() != tssms.size()) shift.assign(tssms.size(), 0.0);
  for (size_t p = 1; p < tssms.size(); ++p) {
    int first = 0, count = 0;
    if (!Span(tssms[p - 1], tssms[p], n, &first, &count)) continue;
    std::vector<double*> blocks_of;
    for (int i = 0; i < count; ++i) blocks_of.push_back(blocks.pose(first + i));
    blocks_of.push_back(&kappa);
    const double dl = tssms[p].l_m - tssms[p - 1].l_m;
    ceres::LossFunction* loss = &g_loss;
    if (measured) {
      const double variance = 2.0 * pr.edge_sigma_m * pr.edge_sigma_m +
                              pr.encoder_walk_sigma_m_per_sqrt_m *
                                  pr.encoder_walk_sigma_m_per_sqrt_m * dl;
      g_noise.push_back(
          std::make_unique<ceres::ScaledLoss>(nullptr, dl * dl / variance, ceres::TAKE_OWNERSHIP));
      loss = g_noise.back().get();
    }
    problem.AddResidualBlock(
        EdgeDistanceCost::Create(pr.gpr_origin_in_cam, count, tssms[p - 1].crossing.fraction,
                                 tssms[p].crossing.fraction, dl, measured ? nullptr : &shift[p]),
        loss, blocks_of);
  }
  // Plate size: the pattern points' reprojections and their known spacing.
  ceres::ScaledLoss pattern_loss(nullptr, o.pattern_weight, ceres::DO_NOT_TAKE_OWNERSHIP);
  if (pr.use_plate_size && pr.pattern_points && !pr.pattern_distances->empty()) {
    for (const TrackObservation& ob : *pr.pattern_observations) {
      problem.AddResidualBlock(ReprojectionError::Create(ob.normalized, pr.fx, pr.fy, ob.sigma_px),
                               &huber, blocks.pose(ob.track), blocks.pattern(ob.point));
    }
    for (const PatternDistance& d : *pr.pattern_distances) {
      problem.AddResidualBlock(PatternDistanceCost::Create(d.distance_m), &pattern_loss,
                               blocks.pattern(d.a), blocks.pattern(d.b));
    }
  }
  if (problem.HasParameterBlock(&kappa) && !kappa_free) problem.SetParameterBlockConstant(&kappa);
  for (int k = 0; k < n; ++k) {
    if (problem.HasParameterBlock(blocks.pose(k)))
      problem.SetManifold(blocks.pose(k), new PoseManifold);
  }
  // The first frame is the world frame.
  if (problem.HasParameterBlock(blocks.pose(0))) problem.SetParameterBlockConstant(blocks.pose(0));

  ceres::Solver::Options so;
  // Eliminate only the map points (their residuals are all 2-dimensional
  // reprojections of one pose and one point, Ceres's fast Schur case); poses,
  // kappa and the plate pattern points stay in the reduced system, in the
  // order of PoseBlocks' buffer.
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (Eigen::Vector3d& x : *pr.points) {
    if (problem.HasParameterBlock(x.data())) ordering->AddElementToGroup(x.data(), 0);
  }
  const auto keep = [&](double* block) {
    if (problem.HasParameterBlock(block)) ordering->AddElementToGroup(block, 1);
  };
  for (int k = 0; k < n; ++k) keep(blocks.pose(k));
  keep(&kappa);
  if (pr.use_plate_size && pr.pattern_points) {
    for (size_t i = 0; i < pr.pattern_points->size(); ++i)
      keep(blocks.pattern(static_cast<int>(i)));
  }
  so.linear_solver_ordering = ordering;
  so.linear_solver_type = ceres::SPARSE_SCHUR;
  so.max_num_iterations = o.iterations;
  so.function_tolerance = o.function_tolerance;
  so.trust_region_strategy_type = o.dogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  const auto max_g = [&] {
    double g = 0.0;
    for (size_t p = 1; p < tssms.size(); ++p) {
      g = std::max(g, std::abs(GResidual(blocks, pr.gpr_origin_in_cam, tssms[p - 1], tssms[p],
                                         kappa)));
    }
    return g;
  };
  double alpha = o.alpha0, beta = o.beta0;
  double last_g = max_g();
  for (int step_index = 1;; ++step_index) {
    const auto start = std::chrono::steady_clock::now();
    f_loss.Reset(new ceres::ScaledLoss(nullptr, alpha, ceres::TAKE_OWNERSHIP),
                 ceres::TAKE_OWNERSHIP);
    if (!measured)
      g_loss.Reset(new ceres::ScaledLoss(nullptr, beta, ceres::TAKE_OWNERSHIP),
                   ceres::TAKE_OWNERSHIP);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    ContinuationStep step;
    step.alpha = alpha;
    step.beta = measured ? 0.0 : beta;
    step.iterations = static_cast<int>(summary.iterations.size());
    step.relative_terms = relative_terms;
    step.initial_cost = summary.initial_cost;
    step.final_cost = summary.final_cost;
    step.kappa = kappa;
    step.termination = ceres::TerminationTypeToString(summary.termination_type);
    step.max_g = max_g();
    double f2 = 0.0;
    int nf = 0;
    for (int k = 1; k < n; ++k) {
      if (increment[k] < EncoderIncrementCost::kStanding) continue;
      const EncoderIncrementCost cost(pr.gpr_origin_in_cam, &increment[k]);
      double r = 0.0;
      cost(blocks.pose(k - 1), blocks.pose(k), &kappa, &r);
      f2 += r * r;
      ++nf;
    }
    step.rms_f = nf ? std::sqrt(f2 / nf) : 0.0;
    for (int k = 0; k < n; ++k) track.cam_from_world[k] = blocks.CamFromWorld(k);
    // Re-sync: the frames' encoder readings from the track just solved (in
    // true metres once kappa is estimated, the encoder's in kappa's), and F's
    // increments with them.
    bool settled = true;
    if (step_index <= o.max_resync_rounds) {
      std::vector<Eigen::Vector3d> g(n);
      for (int k = 0; k < n; ++k) g[k] = GprOriginOf(blocks.pose(k), pr.gpr_origin_in_cam);
      FrameSync next = SyncFrames(tssms, g, pr.scans_per_m, kappa);
      step.max_scan_change = 0.0;
      for (int k = 0; k < n; ++k)
        step.max_scan_change = std::max(step.max_scan_change, std::abs(next.scan[k] - pr.sync->scan[k]));
      *pr.sync = std::move(next);
      take_sync();
      settled = step.max_scan_change < o.resync_tolerance_scans;
    }
    step.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    steps.push_back(step);
    if (on_step) on_step(step);
    if (((measured || step.max_g < o.g_tolerance) && settled) || step_index >= o.max_steps) break;
    // Measured, G keeps its weights; held hard, its weight and shifts grow.
    if (!measured && o.multipliers) {
      for (size_t p = 1; p < tssms.size(); ++p)
        shift[p] += GResidual(blocks, pr.gpr_origin_in_cam, tssms[p - 1], tssms[p], kappa);
      // The multiplier is 2 beta s: a larger beta keeps it with a smaller shift.
      if (step.max_g >= o.g_tolerance && step.max_g > o.g_progress * last_g &&
          beta < o.beta_max) {
        const double grown = std::min(o.beta_max, beta * o.growth);
        for (double& x : shift) x *= beta / grown;
        beta = grown;
      }
    } else if (!measured) {
      beta = std::min(o.beta_max, beta * o.growth);
    }
    alpha = std::min(o.alpha_max, alpha * std::sqrt(o.growth));
    last_g = step.max_g;
  }
  pr.kappa = kappa;
  if (pr.use_plate_size && pr.pattern_points) {
    for (size_t i = 0; i < pr.pattern_points->size(); ++i) {
      const double* x = blocks.pattern(static_cast<int>(i));
      (*pr.pattern_points)[i] = Eigen::Vector3d(x[0], x[1], x[2]);
    }
  }
  return steps;
}

}  // namespace trisense::core
