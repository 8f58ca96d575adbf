#pragma once
// The paper's eq. (10): min C(X, R, T) + alpha F(X, T) + beta G(X, T) over the
// map points and every frame's pose, in Ceres. C is the robust (Huber)
// reprojection error of every frame's observations; F and G are the encoder
// penalties of fusion_costs.h. As the paper does, alpha and beta start small
// and grow by a factor per step, each solve warm-started from the last, until
// G's largest relative residual is below a tolerance (G is the hard
// constraint, beta > alpha, and beta grows faster).
//
// A pure penalty needs beta so large (1e8 on a relative residual) that the
// problem is stiff: Levenberg-Marquardt then crawls along the constraint,
// tens of iterations a solve, none converging in the iterations a survey
// can afford. With `multipliers` (the default) G's constraint is solved by
// the method of multipliers instead (Nocedal & Wright, Numerical
// Optimization, 17.3): after each step every G residual gets a shift s_p +=
// r_G,p, the next step minimises beta (r_G + s)^2, and beta grows only when
// a step has not cut the largest |r_G| to `g_progress` of the last; the
// minimum is the constrained one (r_G = 0) without beta having to grow
// further, and the steps after the first at beta's largest converge in a
// few to a few tens of iterations. `multipliers: false` is the paper's plain
// continuation.
//
// F's increments come from the sync (eqs. 3-5: the track's own length from
// the first TSSM), so F holds each step near the last track's shape; the
// paper re-syncs after the optimisation and optimises again. Here the
// re-sync follows every step (up to `max_resync_rounds` of them), in the
// same Ceres problem: the shape F holds moves with the solution instead of
// pulling against G for a whole continuation. It stops when G is within its
// tolerance and no frame's scan moved by more than `resync_tolerance_scans`
// (or after `max_steps`). Until the sync first settles, a step is solved to
// `function_tolerance_unsettled` only (its optimum moves with the next
// re-sync anyway); from then on to `function_tolerance`, and the run ends
// on such a step. The first frame's pose is held fixed: it is the
// world frame W (the remaining gauge once F and G fix the scale). Each solve
// is Powell's dogleg with a sparse Cholesky by default (`solver`, below).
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
// the GPR bars' encoder lengths then make kappa observable through G. The
// camera then measures metres itself, and G is weighed as the measurement it
// is (`measured_g`): residual p by 1 / sigma_p^2, sigma_p^2 = (2 e^2 + w^2
// dl_p) / dl_p^2 with e a TSSM's edge sigma and w the wheel's random walk
// (m / sqrt(m), rig.yaml; where the cart turns, the turns' walk over the
// travel in turns, TravelInTurns), no continuation and no multipliers on it; the
// steps re-sync until the association settles. Without the plate size G is
// weighed so too when w is above `measured_g_walk_sigma` (a slipping wheel).
// Weighed so, G and F are all that set the map's scale, to which C is
// blind, and they are a small share of the cost: F then keeps the weight
// `alpha_measured` at every step, and each solve's function tolerance is
// relative to the share of the cost that is not C's.
//
// A TSSM is where the GPR origin passes a plate edge, and both move with
// the poses: after each solve the caller's `refresh_tssms` re-finds the
// crossings on the track just solved, and G's terms are rebuilt between
// them before the re-sync.

#include <functional>
#include <string>
#include <vector>

#include "core/fusion_types/fusion_types.h"
#include "core/io/option_keys.h"
#include "core/sync/sync.h"

namespace trisense::core {

struct TrackObservation {
  int track = 0;  // track index
  int point = 0;
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;
};

// A known distance between two pattern points (indices into pattern_points),
// both on plate edge `edge` (the distances on one edge share its points).
struct PatternDistance {
  int a = 0, b = 0;
  double distance_m = 0.0;
  int edge = 0;
};

// Eq. (10)'s unknowns (the track, the map points, kappa: in/out) and what
// holds them: the reprojections, the TSSMs and the frames' sync to scans.
struct PenalisedFusionProblem {
  CameraTrack* track = nullptr;
  std::vector<Eigen::Vector3d>* points = nullptr;
  const std::vector<TrackObservation>* observations = nullptr;
  Eigen::Vector3d gpr_origin_in_cam = Eigen::Vector3d::Zero();
  const std::vector<Tssm>* tssms = nullptr;
  FrameSync* sync = nullptr;  // in/out: re-synced after each step
  double scans_per_m = 1.0;   // the GPR's, for the sync's scans
  double fx = 0.0, fy = 0.0;  // the camera's focal lengths, pixels (to weigh the reprojections)
  // Plate size (optional).
  bool use_plate_size = false;
  std::vector<Eigen::Vector3d>* pattern_points = nullptr;
  const std::vector<TrackObservation>* pattern_observations =
      nullptr;  // point = index into pattern_points
  const std::vector<PatternDistance>* pattern_distances = nullptr;
  double kappa = 1.0;  // in/out: the encoder's scale factor
  // The encoder's distance between two TSSMs errs by both TSSMs' edge
  // localisation and by the slips between them (a random walk): G's noise,
  // when G is weighed as a measurement (options.measured_g).
  double edge_sigma_m = 0.0;                          // one TSSM's encoder reading, 1 sigma
  double encoder_walk_sigma_m_per_sqrt_m = 0.0;       // rig.yaml's, on the straights
  double encoder_turn_walk_sigma_m_per_sqrt_m = 0.0;  // rig.yaml's in turns (0: the straights')
  // The encoder travel in turns between TSSMs p-1 and p (index p;
  // TravelInTurns; empty: none).
  std::vector<double> turn_m;
  // In/out: the multipliers' shift of each G residual (index p: TSSMs p-1, p;
  // empty: none yet), so that a re-sync's solve starts from the last.
  std::vector<double> g_shift;
  // Re-finds the TSSMs' crossings (in *tssms) on the track as written back
  // after each solve (optional): a TSSM is where the GPR origin passes a
  // plate edge, and both move with the poses. G's terms are then rebuilt
  // between the crossings found, before the re-sync.
  std::function<void()> refresh_tssms;
};

// The continuation schedule of the penalty weights (alpha on F, beta on G)
// and of G's multipliers, the stop and the solver's limits.
struct PenalisedFusionOptions {
  double alpha0 = 1e2;     // first weight of F (it grows by sqrt(growth) per step: F stays soft)
  double alpha_max = 1e5;  // last weight of F
  // F's weight, the same at every step, when G is weighed by its noise. Each
  // re-sync recomputes F's increments from the track just solved (eqs. 3-5),
  // so from the second step on F holds the track where it is; G, weighed by
  // its noise, would be no match for a growing alpha (docs/tuning.md).
  double alpha_measured = 1.0;
  double beta0 = 1e4;  // first weight of G (it grows by growth per step: G becomes hard)
  // Factor per continuation step. Smaller steps start each solve nearer its
  // optimum (docs/tuning.md).
  double growth = 10.0;
  double beta_max = 1e8;  // last weight of G
  // With the plate size the camera measures metres and kappa is free: G is
  // then one more measurement, each distance weighed by its noise (1 /
  // sigma^2 of the relative residual), not a constraint that would force the
  // slips between two TSSMs into the track.
  bool measured_g = true;
  // Without the plate size the encoder is the only metre. While its walk is
  // small G is held hard (the reprojections, many and correlated, would
  // outweigh a G weighed by its noise); above this walk sigma (rig.yaml's,
  // m / sqrt(m)) G is weighed by its noise, as a hard G would force the
  // slips into the track (the threshold's study: docs/tuning.md).
  double measured_g_walk_sigma = 0.012;
  double g_tolerance =
      1e-3;  // stop when every |r_G| is below this (relative; 0.6 mm over a 0.6 m plate)
  bool multipliers = true;     // the method of multipliers on G (false: the plain penalty)
  double g_progress = 0.25;    // with multipliers, beta grows when max |r_G| fell less than this
  int max_steps = 12;          // continuation steps at most
  int max_resync_rounds = 12;  // re-sync after each of the first this many steps (0: never)
  // Settled when no frame's scan moves more. Each re-sync recomputes every
  // frame's reading as the track's length from the first TSSM, so the frames
  // far from it swing by a scan or so from step to step (2 scans: 5 mm at
  // 390 scans/m; docs/tuning.md).
  double resync_tolerance_scans = 2.0;
  int iterations = 60;  // trust-region iterations per solve at most
  // A step has converged when the cost changes by less (relative; on
  // paper_bridge the cost ends near 1600, so 1e-3 stops at a change of
  // about 1.6).
  double function_tolerance = 1e-3;
  // The same for the steps before the sync first settles (until a re-sync
  // moves no frame by resync_tolerance_scans): such a step's optimum moves
  // with the next re-sync, so it need not be solved as tightly.
  double function_tolerance_unsettled = 1e-2;
  // Each step's trust region and the solver of its linear systems (the
  // reduced system over the poses, once Ceres has eliminated the map points):
  //   lm_cg            Levenberg-Marquardt; conjugate gradients on the Schur
  //                    complement (Ceres ITERATIVE_SCHUR, SCHUR_JACOBI), each
  //                    system to `cg_tolerance` (relative residual);
  //   dogleg_cholesky  Powell's dogleg; CHOLMOD's sparse Cholesky of the
  //                    Schur complement (SPARSE_SCHUR): a rejected step
  //                    shrinks the region without a new factorisation;
  //   lm_cholesky      Levenberg-Marquardt; the sparse Cholesky.
  // Levenberg-Marquardt stops early where a direction is weakly held (the
  // track's stretch between TSSMs when G is weighed by a slipping wheel's
  // noise), so the dogleg is the default for both (docs/tuning.md). With
  // lm_cg, a solve that reaches `iterations` (LM crawls where G is stiff) is
  // finished by dogleg_cholesky from where it stopped.
  std::string solver = "dogleg_cholesky";
  std::string solver_unsettled = "dogleg_cholesky";
  double cg_tolerance = 0.01;
  double pattern_weight = 1e6;  // weight of the pattern distances (squared relative error)
  // The between-frame term, for frames with fewer reprojections than this.
  int min_observations = 20;
  double relative_sigma_rad = 0.002;       // rotation, 1 sigma (0.11 degrees)
  double relative_sigma_direction = 0.02;  // direction of travel, 1 sigma (radians, about)
  double relative_sigma_length = 0.2;      // step length, 1 sigma, relative
  // Where the cart turns (TravelInTurns): its direction of travel over the
  // turn_window_m before a frame and the turn_window_m after it differ by
  // more than turn_heading_rad. A pass's wander (paper_bridge: 2.5 cm at
  // 1.2 m wavelengths) turned the direction by 0.20-0.23 rad at most over
  // such windows (the true camera track of four surveys), a U-turn of
  // 0.5 m radius turns it by up to 1.5 rad.
  double turn_window_m = 0.75;
  double turn_heading_rad = 0.3;

  // The reprojections each frame brings to C (about; the fusion picks them).
  int observations_per_frame = 40;  // a non-keyframe
  int observations_per_keyframe = 80;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"alpha0", "", "first weight of F, the encoder increments", 1e-6, 1e12}, o.alpha0);
    v({"alpha_max", "", "last weight of F", 1e-6, 1e12}, o.alpha_max);
    v({"alpha_measured", "",
       "weight of F at every step when G is weighed by the encoder's noise (measured_g)", 1e-6,
       1e12},
      o.alpha_measured);
    v({"beta0", "", "first weight of G, the edge-to-edge encoder distances", 1e-6, 1e14}, o.beta0);
    v({"beta_max", "", "last weight of G", 1e-6, 1e14}, o.beta_max);
    v({"measured_g", "",
       "with the plate size, weigh G by the encoder's noise (TSSM edges, rig.yaml walk sigma) "
       "instead of holding it hard"},
      o.measured_g);
    v({"measured_g_walk_sigma", "m/sqrt(m)",
       "without the plate size, weigh G by the encoder's noise (kappa stays 1) when rig.yaml's "
       "walk sigma is above this; hold it hard below",
       0.0, 1e3},
      o.measured_g_walk_sigma);
    v({"growth", "", "factor per continuation step (beta; alpha by its square root)", 1.0001, 1e6},
      o.growth);
    v({"g_tolerance", "", "stop when every relative |r_G| is below this", 1e-9, 1}, o.g_tolerance);
    v({"multipliers", "", "solve G by the method of multipliers (false: the plain penalty)"},
      o.multipliers);
    v({"g_progress", "",
       "with multipliers, beta grows when a step leaves max |r_G| above this share of the last",
       1e-6, 1},
      o.g_progress);
    v({"max_steps", "", "continuation steps at most", 1, 1000}, o.max_steps);
    v({"max_resync_rounds", "", "re-sync after each of the first this many steps (0: never)", 0,
       1000},
      o.max_resync_rounds);
    v({"resync_tolerance_scans", "scans", "the sync has settled when no frame's scan moves more",
       0.0, 1e6},
      o.resync_tolerance_scans);
    v({"iterations", "",
       "trust-region iterations per solve at most (lm_cg: the dogleg then finishes it, as "
       "many again)",
       1, 1000},
      o.iterations);
    v({"function_tolerance", "", "a step has converged when the cost changes by less (relative)",
       1e-16, 1},
      o.function_tolerance);
    v({"function_tolerance_unsettled", "",
       "the same for the steps before the sync first settles (a re-sync moves no frame by "
       "resync_tolerance_scans); those after, the last among them, use function_tolerance",
       1e-16, 1},
      o.function_tolerance_unsettled);
    v({"solver", "",
       "the tight steps' trust region and linear solver: dogleg_cholesky (Powell's dogleg, "
       "sparse Cholesky), lm_cg (Levenberg-Marquardt, conjugate gradients on the Schur "
       "complement) or lm_cholesky"},
      o.solver);
    v({"solver_unsettled", "",
       "the same for the loose steps, before the sync first settles "
       "(function_tolerance_unsettled)"},
      o.solver_unsettled);
    v({"cg_tolerance", "",
       "lm_cg: each linear system solved to this relative residual (Ceres's eta)", 1e-10, 0.9},
      o.cg_tolerance);
    v({"pattern_weight", "", "weight of the plate-size distances", 0.0, 1e14}, o.pattern_weight);
    v({"min_observations", "", "frames with fewer reprojections get the between-frame term", 0,
       10000},
      o.min_observations);
    v({"relative_sigma_rad", "rad", "between-frame rotation, 1 sigma", 1e-6, 1},
      o.relative_sigma_rad);
    v({"relative_sigma_direction", "rad", "between-frame direction of travel, 1 sigma", 1e-6, 1},
      o.relative_sigma_direction);
    v({"relative_sigma_length", "", "between-frame step length, 1 sigma, relative", 1e-6, 10},
      o.relative_sigma_length);
    v({"turn_window_m", "m",
       "a frame is in a turn (G weighed by rig.yaml's turn walk there) where the direction of "
       "travel over this much encoder travel before it and after it differ by more than "
       "turn_heading_rad",
       0.01, 100},
      o.turn_window_m);
    v({"turn_heading_rad", "rad", "see turn_window_m", 1e-3, 3.14159}, o.turn_heading_rad);
    v({"observations_per_frame", "", "reprojections a non-keyframe brings to eq. (10)", 1, 100000},
      o.observations_per_frame);
    v({"observations_per_keyframe", "", "reprojections a keyframe brings to eq. (10)", 1, 100000},
      o.observations_per_keyframe);
  }
  Status Check() const {
    TS_RETURN_IF_ERROR(CheckOptions(*this));
    for (const auto& [key, value] : {std::pair<const char*, const std::string&>{"solver", solver},
                                     {"solver_unsettled", solver_unsettled}}) {
      if (value != "lm_cg" && value != "dogleg_cholesky" && value != "lm_cholesky")
        return Status::Error(std::string(key) +
                             ": must be lm_cg, dogleg_cholesky or lm_cholesky (got " + value + ")");
    }
    return Status::Ok();
  }
};

// One continuation step: one solve at the weights (alpha, beta).
struct ContinuationStep {
  int relative_terms = 0;          // between-frame terms in the problem
  double alpha = 0.0, beta = 0.0;  // beta 0: G weighed by its noise (measured_g)
  int iterations = 0;
  int rejected_steps = 0;  // candidate steps the trust region turned down
  double initial_cost = 0.0, final_cost = 0.0;
  double max_g = 0.0;  // largest |r_G| after the step
  double rms_f = 0.0;  // rms r_F after the step
  double kappa = 1.0;
  double max_scan_change = -1.0;  // the re-sync after the step: largest scan moved (-1: none)
  double seconds = 0.0;
  double function_tolerance = 0.0;  // the solve's (tight, or loose while unsettled)
  std::string solver;               // the solve's (solver, or solver_unsettled)
  std::string termination;
  // lm_cg: "dogleg_cholesky" when Levenberg-Marquardt reached `iterations`
  // and the dogleg finished the solve (iterations and rejected_steps count
  // both; termination is the dogleg's); empty otherwise.
  std::string finished_by;

  // Ended where it started, after the trust region turned its steps down,
  // while G, held hard, still asks for more: the schedule stalled. A solve
  // whose first candidate changes the cost by less than its function
  // tolerance ends where it started too (Ceres does not take that step), but
  // its cost has converged: no step was turned down.
  bool Stalled(double g_tolerance) const {
    return beta > 0.0 && final_cost >= initial_cost && rejected_steps > 0 && max_g > g_tolerance;
  }
};

// Called after each step and its re-sync, with the track (and the sync) updated.
using StepFn = std::function<void(const ContinuationStep&)>;

// Solves in place; returns one report per continuation step.
std::vector<ContinuationStep> SolvePenalisedFusion(PenalisedFusionProblem& problem,
                                                   const PenalisedFusionOptions& options,
                                                   const StepFn& on_step = nullptr);

// The unweighted relative G residuals of the current poses (one per TSSM pair).
std::vector<double> GResiduals(const PenalisedFusionProblem& problem);

// How well the current poses agree with G within the encoder's noise: the
// sum over the TSSM pairs of r_G,p^2 / sigma_p^2 (sigma_p as measured_g
// weighs them), and the pairs summed (those with noise and frames between).
struct GChiSquare {
  double chi2 = 0.0;
  int pairs = 0;
};
GChiSquare GNoiseChiSquare(const PenalisedFusionProblem& problem);

// The encoder travel in turns between consecutive TSSMs (index p: TSSMs p-1
// and p; index 0 is 0), from the GPR origin's track g and each track
// index's encoder reading l_m (the sync's). A frame k is in a turn where the
// chords g[k] - g[a] and g[b] - g[k], a and b the frames window_m of travel
// before and after it, differ in direction by more than heading_rad (none
// where a window runs past the track's ends); the step into frame k is
// turn travel when frame k is.
std::vector<double> TravelInTurns(const std::vector<Tssm>& tssms,
                                  const std::vector<Eigen::Vector3d>& g,
                                  const std::vector<double>& l_m, double window_m,
                                  double heading_rad);

// The variance of the wheel's random walk (its slips) over travel_m of
// encoder travel, turn_m of it in turns: walk^2 (travel - turn) +
// turn_walk^2 turn, m^2 (turn_walk 0: the straights' walk).
double EncoderWalkVariance(double walk, double turn_walk, double travel_m, double turn_m);

}  // namespace trisense::core
