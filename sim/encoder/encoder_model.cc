#include "sim/encoder/encoder_model.h"

#include <algorithm>
#include <cmath>

#include "core/io/check.h"
#include "sim/random/rng.h"

namespace trisense::sim {

EncoderModel::EncoderModel(const EncoderConfig& config, const CartPath& path, std::uint64_t seed)
    : config_(config), path_length_m_(path.length_m()) {
  // Slips: a Poisson process along the path, rate slip_rate_per_m on the
  // straights and turn_slip_factor times that in turns (by thinning).
  if (config.slip_rate_per_m <= 0.0 || config.slip_max_m <= 0.0) return;
  Rng rng(seed, 0, Stream::kEncoder);
  const double max_rate = config.slip_rate_per_m * std::max(1.0, config.turn_slip_factor);
  double s = rng.Exponential(max_rate);
  while (s < path_length_m_) {
    const bool in_turn = path.At(s).pass < 0;
    const double rate = config.slip_rate_per_m * (in_turn ? config.turn_slip_factor : 1.0);
    if (rng.Uniform() * max_rate < rate) {
      // Magnitude between a fifth of the maximum and the maximum, either sign;
      // it acts over four times its size so the reading never runs backwards.
      const double magnitude =
          (rng.Uniform() < 0.5 ? -1.0 : 1.0) * config.slip_max_m * rng.Uniform(0.2, 1.0);
      const double length = std::max(0.02, 4.0 * std::abs(magnitude));
      slips_.push_back({s, length, magnitude, in_turn});
      // One slip at a time: the next cannot start before this one ends.
      s += length;
    }
    s += rng.Exponential(max_rate);
  }
}

double EncoderModel::Reading(double s_m) const {
  double reading = (1.0 + config_.scale_error) * s_m;
  for (const SlipEvent& e : slips_) {
    if (s_m <= e.s_m) break;
    reading += e.magnitude_m * std::min(1.0, (s_m - e.s_m) / e.length_m);
  }
  return reading;
}

std::int64_t EncoderModel::Pulses(double s_m) const {
  return static_cast<std::int64_t>(std::floor(Reading(s_m) * config_.pulses_per_m + 1e-9));
}

double EncoderModel::PathLengthAtReading(double reading_m) const {
  // Reading() is strictly increasing: bisection.
  double lo = 0.0;
  double hi = reading_m / std::max(0.5, 1.0 + config_.scale_error) + 1.0;
  while (Reading(hi) < reading_m) hi *= 2.0;
  for (int it = 0; it < 80 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (Reading(mid) < reading_m ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double EncoderModel::PathLengthOfScan(std::int64_t j, double scans_per_m) const {
  // The GPR counts pulses; scan j fires at the first whole pulse n with n / ppm >= j / spm.
  const double pulses =
      std::ceil(static_cast<double>(j) * config_.pulses_per_m / scans_per_m - 1e-9);
  return PathLengthAtReading(pulses / config_.pulses_per_m);
}

double EncoderModel::WalkSigma(const EncoderConfig& config) {
  // E[u^2] of u uniform in [a, 1]: (1 - a^3) / (3 (1 - a)).
  constexpr double kLow = 0.2;
  const double mean_square = (1.0 - kLow * kLow * kLow) / (3.0 * (1.0 - kLow));
  return config.slip_max_m * std::sqrt(std::max(0.0, config.slip_rate_per_m) * mean_square);
}

double EncoderModel::TurnWalkSigma(const EncoderConfig& config) {
  return WalkSigma(config) * std::sqrt(std::max(0.0, config.turn_slip_factor));
}

double EncoderModel::SlipSum() const {
  double sum = 0.0;
  for (const SlipEvent& e : slips_) sum += e.magnitude_m;
  return sum;
}

}  // namespace trisense::sim
