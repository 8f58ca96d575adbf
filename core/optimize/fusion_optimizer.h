#pragma once
// The paper's eq. (10): min C(X, R, T) + alpha F(X, T) + beta G(X, T) over the
// map points and every frame's pose, in Ceres. C is the robust (Huber)
// reprojection error of every frame's observations; F and G are the encoder
// penalties of fusion_costs.h. As the paper does, alpha and beta start small
// and grow by a factor per step, each solve warm-started from the last, until
// G's largest relative residual is below a tolerance (G is the hard
// constraint, beta > alpha, and beta grows faster). The first frame's pose is held fixed: it is the
// world frame W (the remaining gauge once F and G fix the scale).
//
// A frame with fewer than `min_observations` reprojections in C (an import
// from keyframe SLAM has observations for its keyframes only) is held to its
// neighbours by the between-frame term of fusion_costs.h (RelativePoseCost):
// the relative pose the track had before eq. (10), rotation and direction of
// travel tight, step length loose. Without it such a frame's pose is fixed
// by F alone (one distance), the system is singular and no step is taken.
//
// With the plate size, two more things enter: the encoder's scale factor
// kappa (dividing every encoder distance) and the plates' pattern points,
// whose reprojections join C and whose known spacing ties the map to metres;
// the GPR bars' encoder lengths then make kappa observable through G.

#include <string>
#include <vector>

#include "core/correspondence/correspondence.h"
#include "core/io/option_keys.h"
#include "core/sync/sync.h"
#include "core/virtual_poses/virtual_poses.h"

namespace trisense::core {

struct TrackObservation {
  int track = 0;  // track index
  int point = 0;
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;
};

// A known distance between two pattern points (indices into pattern_points).
struct PatternDistance {
  int a = 0, b = 0;
  double distance_m = 0.0;
};

// Eq. (10)'s unknowns (the track, the map points, kappa: in/out) and what
// holds them: the reprojections, the TSSMs and the frames' sync to scans.
struct PenalisedFusionProblem {
  CameraTrack* track = nullptr;
  std::vector<Eigen::Vector3d>* points = nullptr;
  const std::vector<TrackObservation>* observations = nullptr;
  Eigen::Vector3d gpr_origin_in_cam = Eigen::Vector3d::Zero();
  const std::vector<Tssm>* tssms = nullptr;
  const FrameSync* sync = nullptr;
  double fx = 500.0, fy = 500.0;
  // Plate size (optional).
  bool use_plate_size = false;
  std::vector<Eigen::Vector3d>* pattern_points = nullptr;
  const std::vector<TrackObservation>* pattern_observations =
      nullptr;  // point = index into pattern_points
  const std::vector<PatternDistance>* pattern_distances = nullptr;
  double kappa = 1.0;  // in/out: the encoder's scale factor
};

// The continuation schedule of the penalty weights (alpha on F, beta on G),
// the stop and the solver's limits.
struct PenalisedFusionOptions {
  double alpha0 = 1e2;     // first weight of F (it grows by sqrt(growth) per step: F stays soft)
  double alpha_max = 1e5;  // last weight of F
  double beta0 = 1e4;      // first weight of G (it grows by growth per step: G becomes hard)
  double growth = 100.0;   // factor per continuation step
  double beta_max = 1e8;   // last weight of G
  double g_tolerance =
      1e-3;            // stop when every |r_G| is below this (relative; 0.6 mm over a 0.6 m plate)
  int iterations = 6;  // Levenberg-Marquardt iterations per step
  double pattern_weight = 1e6;  // weight of the pattern distances (squared relative error)
  // The between-frame term, for frames with fewer reprojections than this.
  int min_observations = 20;
  double relative_sigma_rad = 0.002;      // rotation, 1 sigma (0.11 degrees)
  double relative_sigma_direction = 0.02;  // direction of travel, 1 sigma (radians, about)
  double relative_sigma_length = 0.2;      // step length, 1 sigma, relative

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"alpha0", "", "first weight of F, the encoder increments", 1e-6, 1e12}, o.alpha0);
    v({"alpha_max", "", "last weight of F", 1e-6, 1e12}, o.alpha_max);
    v({"beta0", "", "first weight of G, the edge-to-edge encoder distances", 1e-6, 1e14}, o.beta0);
    v({"beta_max", "", "last weight of G", 1e-6, 1e14}, o.beta_max);
    v({"growth", "", "factor per continuation step (beta; alpha by its square root)", 1.0001, 1e6},
      o.growth);
    v({"g_tolerance", "", "stop when every relative |r_G| is below this", 1e-9, 1}, o.g_tolerance);
    v({"iterations", "", "Levenberg-Marquardt iterations per continuation step", 1, 1000},
      o.iterations);
    v({"pattern_weight", "", "weight of the plate-size distances", 0.0, 1e14}, o.pattern_weight);
    v({"min_observations", "", "frames with fewer reprojections get the between-frame term", 0,
       10000},
      o.min_observations);
    v({"relative_sigma_rad", "rad", "between-frame rotation, 1 sigma", 1e-6, 1}, o.relative_sigma_rad);
    v({"relative_sigma_direction", "rad", "between-frame direction of travel, 1 sigma", 1e-6, 1},
      o.relative_sigma_direction);
    v({"relative_sigma_length", "", "between-frame step length, 1 sigma, relative", 1e-6, 10},
      o.relative_sigma_length);
  }
  Status Check() const { return CheckOptions(*this); }
};

// One continuation step: one solve at the weights (alpha, beta).
struct ContinuationStep {
  int relative_terms = 0;  // between-frame terms in the problem
  double alpha = 0.0, beta = 0.0;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  double max_g = 0.0;  // largest |r_G| after the step
  double rms_f = 0.0;  // rms r_F after the step
  double kappa = 1.0;
  double seconds = 0.0;
  std::string termination;

  // Ended where it started while G still asks for more: the schedule stalled.
  bool Stalled(double g_tolerance) const {
    return final_cost >= initial_cost && max_g > g_tolerance;
  }
};

// Solves in place; returns one report per continuation step.
std::vector<ContinuationStep> SolvePenalisedFusion(PenalisedFusionProblem& problem, const PenalisedFusionOptions& options);

// The unweighted relative G residuals of the current poses (one per TSSM pair).
std::vector<double> GResiduals(const PenalisedFusionProblem& problem);

}  // namespace trisense::core
