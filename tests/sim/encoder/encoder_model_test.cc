#include "sim/encoder/encoder_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trisense::sim {
namespace {

CartPath Path() {
  TrajectoryConfig t;
  t.passes = 3;
  t.start_x_m = 1.0;
  t.end_x_m = 9.0;
  return CartPath(t, 3);
}

TEST(EncoderModel, WithoutSlipsReadsScaledPathWithinOnePulse) {
  const CartPath path = Path();
  EncoderConfig c;
  c.scale_error = 0.015;
  c.slip_rate_per_m = 0.0;
  const EncoderModel enc(c, path, 1);
  EXPECT_TRUE(enc.slips().empty());
  for (double s = 0.0; s < path.length_m(); s += 0.731) {
    const double pulses_as_m = static_cast<double>(enc.Pulses(s)) / c.pulses_per_m;
    EXPECT_NEAR(pulses_as_m, (1.0 + c.scale_error) * s, 1.0 / c.pulses_per_m) << s;
    EXPECT_LE(pulses_as_m, (1.0 + c.scale_error) * s + 1e-12);
  }
}

TEST(EncoderModel, AccumulatedErrorIsTheSumOfTheSlips) {
  const CartPath path = Path();
  EncoderConfig c;
  c.scale_error = -0.01;
  c.slip_rate_per_m = 0.5;
  c.slip_max_m = 0.02;
  const EncoderModel enc(c, path, 7);
  ASSERT_GT(enc.slips().size(), 5u);
  double sum = 0.0;
  bool under = false, over = false;
  for (const SlipEvent& e : enc.slips()) {
    sum += e.magnitude_m;
    under = under || e.magnitude_m < 0;
    over = over || e.magnitude_m > 0;
    EXPECT_LE(std::abs(e.magnitude_m), c.slip_max_m);
  }
  EXPECT_TRUE(under && over) << "slips should both under- and over-count";
  const double end = path.length_m();
  EXPECT_NEAR(enc.Reading(end) - (1.0 + c.scale_error) * end, sum, 1e-9);
  // Whole pulses lose less than one pulse to quantisation.
  EXPECT_NEAR(static_cast<double>(enc.Pulses(end)) / c.pulses_per_m,
              (1.0 + c.scale_error) * end + sum, 1.0 / c.pulses_per_m);
}

TEST(EncoderModel, ReadingNeverRunsBackwards) {
  const CartPath path = Path();
  EncoderConfig c;
  c.slip_rate_per_m = 2.0;
  c.slip_max_m = 0.05;
  const EncoderModel enc(c, path, 11);
  double previous = -1.0;
  for (double s = 0.0; s < path.length_m(); s += 0.001) {
    const double r = enc.Reading(s);
    EXPECT_GE(r, previous);
    previous = r;
  }
}

TEST(EncoderModel, SlipsAreMoreLikelyInTurns) {
  TrajectoryConfig t;
  t.passes = 30;
  t.start_x_m = 1.0;
  t.end_x_m = 5.0;
  const CartPath path(t, 5);
  EncoderConfig c;
  c.slip_rate_per_m = 0.5;
  c.turn_slip_factor = 5.0;
  const EncoderModel enc(c, path, 5);
  double straight_m = 0.0;
  for (const auto& [a, b] : path.pass_intervals()) straight_m += b - a;
  const double turn_m = path.length_m() - straight_m;
  int in_turn = 0;
  for (const SlipEvent& e : enc.slips()) in_turn += e.in_turn;
  const double rate_turn = in_turn / turn_m;
  const double rate_straight = (enc.slips().size() - in_turn) / straight_m;
  EXPECT_NEAR(rate_straight, c.slip_rate_per_m, 0.2);
  EXPECT_GT(rate_turn, 3.0 * rate_straight);
}

// rig.yaml's walk sigma is the slips' own statistics: over many surveys the
// straights' slip sum per square-root metre scatters by it.
TEST(EncoderModel, WalkSigmaIsTheSpreadOfTheSlipsOnStraights) {
  const CartPath path = Path();
  EncoderConfig c;
  c.slip_rate_per_m = 0.4;
  c.slip_max_m = 0.02;
  c.turn_slip_factor = 1.0;  // the walk is the straights'; here the turns walk alike
  double sum_sq = 0.0;
  const int surveys = 4000;
  for (int seed = 0; seed < surveys; ++seed) {
    const double sum = EncoderModel(c, path, seed).SlipSum();
    sum_sq += sum * sum;
  }
  const double measured = std::sqrt(sum_sq / surveys / path.length_m());
  // 4000 surveys: the rms is known to about 1/sqrt(2 * 4000) = 1.1 %.
  EXPECT_NEAR(measured, EncoderModel::WalkSigma(c), 0.05 * EncoderModel::WalkSigma(c));
  c.slip_rate_per_m = 0.0;
  EXPECT_EQ(EncoderModel::WalkSigma(c), 0.0);
}

// And rig.yaml's turn walk sigma is that of the slips in turns.
TEST(EncoderModel, TurnWalkSigmaIsTheSpreadOfTheSlipsInTurns) {
  const CartPath path = Path();
  double straight_m = 0.0;
  for (const auto& [a, b] : path.pass_intervals()) straight_m += b - a;
  const double turn_m = path.length_m() - straight_m;
  EncoderConfig c;
  c.slip_rate_per_m = 0.1;
  c.slip_max_m = 0.02;
  c.turn_slip_factor = 5.0;
  double sum_sq = 0.0;
  const int surveys = 4000;
  for (int seed = 0; seed < surveys; ++seed) {
    const EncoderModel encoder(c, path, seed);
    double sum = 0.0;
    for (const SlipEvent& e : encoder.slips()) sum += e.in_turn ? e.magnitude_m : 0.0;
    sum_sq += sum * sum;
  }
  const double measured = std::sqrt(sum_sq / surveys / turn_m);
  EXPECT_NEAR(measured, EncoderModel::TurnWalkSigma(c), 0.05 * EncoderModel::TurnWalkSigma(c));
  EXPECT_NEAR(EncoderModel::TurnWalkSigma(c), std::sqrt(5.0) * EncoderModel::WalkSigma(c), 1e-15);
}

TEST(EncoderModel, ScansFireWhenTheCountReachesEachStep) {
  const CartPath path = Path();
  EncoderConfig c;
  c.scale_error = 0.02;
  const EncoderModel enc(c, path, 1);
  const double spm = 390.0;
  for (std::int64_t j : {1, 10, 389, 390, 2000}) {
    const double s = enc.PathLengthOfScan(j, spm);
    // At the trigger the pulse count has just reached j / spm metres, within one pulse.
    const double counted = static_cast<double>(enc.Pulses(s + 1e-9)) / c.pulses_per_m;
    EXPECT_GE(counted + 1e-12, j / spm);
    EXPECT_LT(counted, j / spm + 1.0 / c.pulses_per_m);
  }
}

}  // namespace
}  // namespace trisense::sim
