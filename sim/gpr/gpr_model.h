#pragma once
// A fast GPR forward model: each A-scan is a sum of Ricker wavelets at the
// antenna's centre frequency, one per reflector, at the two-way times of
// ray geometry:
//   direct coupling             t0
//   deck surface                t0 + 2h/c                   r = (1 - n) / (1 + n), n = sqrt(eps_r)
//   metal plate top             t0 + 2(h - thickness)/c     r = -1
//   rebar (cylinder, top d)     t0 + 2h/c + 2 sqrt(d^2 + x^2) / v,   v = c / n
//   slab bottom (depth D)       t0 + 2h/c + 2D / v          r = (n - 1) / (n + 1)
// with x the horizontal distance from the antenna to the bar's axis. The
// plates and the surface share the antenna footprint: a Gaussian of width
// sigma over the plate's outline grown by delta gives the plate's share A
// of the reflection (and 1 - A for the surface); what lies below a plate is
// shadowed to a leak fraction. Amplitudes fall with spreading and with the
// concrete's conductivity; bars parallel to the antenna's field reflect
// most. Field-like additions: the permittivity under the antenna varies along
// the deck (deck.eps_r_sigma), point scatterers in the slab add clutter
// (gpr.clutter), and the antenna rings after the direct wave (gpr.ringing,
// the same in every scan). sigma, delta and the leak are calibrated against the gprMax
// reference of ../shared/data/gprmax (see GprCalibration).

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace trisense::sim {

inline constexpr double kSpeedOfLightMPerNs = 0.299792458;

// Constants of the footprint and shadow. The footprint's width follows
// Annan's footprint radius, A = lambda_c / 4 + h / sqrt(eps_r + 1) (lambda_c
// the wavelength in the concrete, h the antenna's height above it: the
// antenna couples into the ground, so the permittivity widens or narrows
// it); a plate echoes while either antenna is over it, so its outline grows
// with the transmitter-receiver offset. Both factors are fitted to the two
// FDTD geometries of ../shared/data/gprmax at once (1.6 GHz, 20 mm up, eps_r
// 7, 30 mm offset; 0.9 GHz, 50 mm, 5.5, 50 mm): the half-energy crossing
// within 0.9 mm and the 10-90 % ramp within 3 % of each.
struct GprCalibration {
  double footprint_per_radius = 0.857;   // Gaussian footprint width / A
  double edge_growth_per_offset = 0.40;  // plate outline grown by this / Tx-Rx offset
  double shadow_leak = 0.3;              // amplitude that still passes under a plate
  double direct_amplitude = 0.5;         // direct coupling, fraction of full scale
  double reflection_gain = 0.8;  // a perfect reflector at the antenna, fraction of full scale
};

// Where the antenna is: its ground-contact centre and the direction of travel.
struct AntennaPose {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
};

class GprModel {
 public:
  GprModel(const GprConfig& gpr, const World& world, const GprCalibration& calibration = {});

  // One noise-free A-scan: gpr.samples values, full scale = 1.
  void Trace(const AntennaPose& pose, std::span<float> out) const;
  // Fraction of the footprint over plates (0 to 1) at the antenna position.
  double PlateShare(const Eigen::Vector2d& xy_m) const;

  // All scans, in parallel: trace j at poses[j] plus noise keyed by (seed, j),
  // quantised to `bits`. Scan-major. Results do not depend on `threads`.
  std::vector<std::int32_t> BScan(const std::vector<AntennaPose>& poses, std::uint64_t seed,
                                  int threads) const;

  double sample_interval_ns() const { return dt_ns_; }
  const GprConfig& config() const { return gpr_; }

 private:
  void AddWavelet(double t_ns, double amplitude, std::span<float> out) const;

  GprConfig gpr_;
  const World& world_;
  GprCalibration cal_;
  double dt_ns_;
  double sigma_m_;  // footprint width
  double grow_m_;   // plate outline growth
  // Ricker wavelet tabulated at 1/16 of a sample over its support.
  std::vector<float> ricker_;
  double ricker_step_ns_;
  double ricker_half_ns_;
  std::vector<float> ringing_;  // gpr.ringing's part of every scan; empty without
};

}  // namespace trisense::sim
