// The true TSSMs and the span of Table I when the track clips a plate's
// corner: the clip's two crossings are true crossings (tssm.csv keeps them,
// with their traversal's length), but a clip is not a span end, since no GPR
// bar detector can tell a few centimetres of plate from clutter.
#include <gtest/gtest.h>

#include "sim/dataset/tssm_truth.h"
#include "sim/encoder/encoder_model.h"
#include "sim/scenario/scenario.h"
#include "sim/trajectory/cart_motion.h"
#include "sim/world/world.h"

namespace trisense::sim {
namespace {

// paper_bridge on a straight line (no wander) with its first plate turned by
// 45 degrees and moved aside, so that its corner (0.318 m from its centre
// across the track) reaches 1.8 cm over the first pass's line: a 3.6 cm clip.
Scenario CornerClip() {
  return LoadScenario("", {{"trajectory.lateral_wander_m", "0"},
                           {"trajectory.passes", "1"},
                           {"landmarks.0.yaw_deg", "45"},
                           {"landmarks.0.y_m", "-0.30"}})
      .value();
}

TEST(TssmTruth, ACornerClipIsACrossingButNotASpanEnd) {
  const Scenario s = CornerClip();
  const World world(s);
  const CartMotion motion(s);
  const EncoderModel encoder(s.encoder, motion.path(), s.seed);
  const std::vector<TrueCrossing> crossings = FindCrossings(world, motion, encoder);
  ASSERT_EQ(crossings.size(), 4u);
  // The clip: enters and leaves the first plate through adjacent sides.
  EXPECT_EQ(crossings[0].plate, crossings[1].plate);
  EXPECT_TRUE(crossings[0].entering);
  EXPECT_FALSE(crossings[1].entering);
  EXPECT_NE(crossings[0].side, crossings[1].side);
  EXPECT_NEAR(crossings[0].traversal_m, 0.036, 0.002);
  EXPECT_EQ(crossings[1].traversal_m, crossings[0].traversal_m);
  // The second plate, crossed along its 0.6 m length.
  EXPECT_NEAR(crossings[2].traversal_m, 0.6, 0.01);
  const std::optional<CrossingSpan> span = FirstPassSpan(crossings);
  ASSERT_TRUE(span);
  EXPECT_EQ(span->first->p, 3);
  EXPECT_EQ(span->last->p, 4);
}

TEST(TssmTruth, WithoutTheClipTheSpanRunsFromTheFirstEdge) {
  const Scenario s = LoadScenario("", {{"trajectory.passes", "1"}}).value();
  const World world(s);
  const CartMotion motion(s);
  const EncoderModel encoder(s.encoder, motion.path(), s.seed);
  const std::vector<TrueCrossing> crossings = FindCrossings(world, motion, encoder);
  ASSERT_EQ(crossings.size(), 4u);
  for (const TrueCrossing& c : crossings) EXPECT_NEAR(c.traversal_m, 0.6, 0.01);
  const std::optional<CrossingSpan> span = FirstPassSpan(crossings);
  ASSERT_TRUE(span);
  EXPECT_EQ(span->first->p, 1);
  EXPECT_EQ(span->last->p, 4);
}

}  // namespace
}  // namespace trisense::sim
