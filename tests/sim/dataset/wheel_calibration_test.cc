// paper_bridge is calibrated like the paper's deck: over 20 seeds the
// wheel-only error of truth.json (eq. 12 over the first pass) has a median
// between 1.5 and 2.0 % (Table I: 1.83 %), and both the cart's wander and
// the encoder's errors contribute. Computed from the same components
// `trisense simulate` uses for truth.json, without rendering.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim/dataset/tssm_truth.h"
#include "sim/encoder/encoder_model.h"
#include "sim/scenario/scenario.h"
#include "sim/trajectory/cart_motion.h"
#include "sim/world/world.h"

namespace trisense::sim {
namespace {

struct Span {
  double d_gt, path, encoder;
};

Span FirstPass(const Scenario& s) {
  const World world(s);
  const CartMotion motion(s);
  const EncoderModel encoder(s.encoder, motion.path(), s.seed);
  const std::vector<TrueCrossing> crossings = FindCrossings(world, motion, encoder);
  const std::optional<CrossingSpan> span = FirstPassSpan(crossings);
  EXPECT_TRUE(span);
  if (!span) return {0.0, 0.0, 0.0};
  return {(span->last->xyz_m - span->first->xyz_m).norm(), span->last->s_m - span->first->s_m,
          span->last->l_m - span->first->l_m};
}

TEST(WheelCalibration, PaperBridgeWheelErrorIsLikeTheDecksOfThePaper) {
  std::vector<double> e_wheel, wander, encoder;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Scenario s = LoadScenario("", {{"seed", std::to_string(seed)}}).value();
    const Span span = FirstPass(s);
    ASSERT_EQ(
        FindCrossings(World(s), CartMotion(s), EncoderModel(s.encoder, CartMotion(s).path(), seed))
            .size(),
        12u)
        << "seed " << seed << ": the three passes must cross the four edges";
    e_wheel.push_back(100.0 * std::abs(span.encoder - span.d_gt) / span.d_gt);
    wander.push_back(100.0 * (span.path - span.d_gt) / span.d_gt);
    encoder.push_back(100.0 * (span.encoder - span.path) / span.d_gt);
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "median over 20 seeds: e_wheel %.2f %%, wander (path - line) %.2f %%, encoder (reading - "
      "path) %.2f %%\n",
      median(e_wheel), median(wander), median(encoder));
  EXPECT_GE(median(e_wheel), 1.5);
  EXPECT_LE(median(e_wheel), 2.0);
  // Both contribute: the path is measurably longer than the line, and the
  // encoder reads measurably more or less than the path.
  EXPECT_GT(median(wander), 0.3);
  std::vector<double> abs_encoder;
  for (double e : encoder) abs_encoder.push_back(std::abs(e));
  EXPECT_GT(median(abs_encoder), 0.3);
}

}  // namespace
}  // namespace trisense::sim
