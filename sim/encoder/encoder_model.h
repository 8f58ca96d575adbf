#pragma once
// The survey wheel's encoder: the true path length of the GPR origin turned
// into pulses with a calibration (scale) error, random slips and skids (a
// slip adds or loses distance over a short stretch of travel; more likely in
// turns) and quantisation to whole pulses. The GPR fires scan j when the
// encoder distance reaches j / scans_per_m.

#include <cstdint>
#include <vector>

#include "sim/scenario/scenario.h"
#include "sim/trajectory/cart_path.h"

namespace trisense::sim {

struct SlipEvent {
  double s_m = 0.0;          // true path length where it starts
  double length_m = 0.0;     // true path length over which it acts
  double magnitude_m = 0.0;  // distance added to the reading (negative: a skid, distance lost)
  bool in_turn = false;
};

class EncoderModel {
 public:
  EncoderModel(const EncoderConfig& config, const CartPath& path, std::uint64_t seed);

  // Encoder distance before quantisation at true path length s:
  // (1 + scale_error) * s plus the part of each slip already travelled.
  double Reading(double s_m) const;
  // Whole pulses counted at s.
  std::int64_t Pulses(double s_m) const;
  // True path length at which the (continuous) reading reaches `reading_m`.
  double PathLengthAtReading(double reading_m) const;
  // True path length at which the GPR fires scan j (the first pulse at or past j / spm).
  double PathLengthOfScan(std::int64_t j, double scans_per_m) const;

  // 1 sigma of the slips' sum over a metre of straight travel (their random
  // walk: events at slip_rate_per_m, each of either sign and a uniform share
  // of a fifth to all of slip_max_m), metres per square-root metre.
  static double WalkSigma(const EncoderConfig& config);
  // The same in turns, where the slips come turn_slip_factor times as often.
  static double TurnWalkSigma(const EncoderConfig& config);

  const std::vector<SlipEvent>& slips() const { return slips_; }
  double SlipSum() const;
  const EncoderConfig& config() const { return config_; }

 private:
  EncoderConfig config_;
  double path_length_m_;
  std::vector<SlipEvent> slips_;
};

}  // namespace trisense::sim
