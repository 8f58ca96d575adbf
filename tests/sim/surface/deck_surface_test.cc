// A deck that is not flat: the surface's shape, and everything that rests on
// it (the plates, the cart and its GPR origin, the truth) following it.
#include "sim/surface/deck_surface.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/io/csv.h"
#include "sim/dataset/simulate.h"
#include "sim/trajectory/cart_motion.h"
#include "sim/world/world.h"

namespace trisense::sim {
namespace {

TEST(DeckSurface, ACrownFallsByItsSlopeOnEachSideOfItsLine) {
  DeckConfig deck;
  deck.cross_slope = 0.02;
  deck.crown_y_m = 0.5;
  const DeckSurface s(deck, 1);
  EXPECT_FALSE(s.flat());
  EXPECT_DOUBLE_EQ(s.Height(3.0, 0.5), 0.0);
  EXPECT_NEAR(s.Height(3.0, 1.5), -0.02, 1e-12);
  EXPECT_NEAR(s.Height(3.0, -0.5), -0.02, 1e-12);
  // The normal leans away from the crown line on each side.
  EXPECT_NEAR(s.Normal(3.0, 1.5).y(), 0.02 / std::hypot(1.0, 0.02), 1e-12);
  EXPECT_NEAR(s.Normal(3.0, -0.5).y(), -0.02 / std::hypot(1.0, 0.02), 1e-12);
}

TEST(DeckSurface, GradeAndVerticalCurveShapeTheDeckAlongX) {
  DeckConfig deck;
  deck.length_m = 40.0;
  deck.grade = 0.01;
  deck.vertical_curve_m = 1000.0;  // a crest
  const DeckSurface s(deck, 1);
  // Rise by the grade; a crest falls by d^2 / 2R either side of the middle.
  EXPECT_NEAR(s.Height(20.0, 0.0), 0.2, 1e-12);
  EXPECT_NEAR(s.Height(0.0, 0.0), 0.0 - 400.0 / 2000.0, 1e-12);
  EXPECT_NEAR(s.Height(40.0, 0.0), 0.4 - 400.0 / 2000.0, 1e-12);
  // The slope at the ends: grade -+ d / R.
  const Eigen::Vector3d n0 = s.Normal(0.0, 0.0);
  EXPECT_NEAR(-n0.x() / n0.z(), 0.01 + 0.02, 1e-12);
}

TEST(DeckSurface, JointsStepByTheirDrawnMismatch) {
  DeckConfig deck;
  deck.length_m = 20.0;
  deck.texture.joint_spacing_m = 5.0;
  deck.joint_step_m = 0.003;
  const DeckSurface s(deck, 7);
  ASSERT_EQ(s.joint_x().size(), 3u);  // at 5, 10, 15 m
  double below = 0.0;
  for (size_t j = 0; j < s.joint_x().size(); ++j) {
    const double x = s.joint_x()[j];
    EXPECT_NEAR(s.Height(x + 1e-3, 0) - s.Height(x - 1e-3, 0), s.joint_step()[j], 1e-12);
    below += std::abs(s.joint_step()[j]);
  }
  EXPECT_GT(below, 0.0);
  // No steps without the key: a flat deck.
  deck.joint_step_m = 0.0;
  EXPECT_TRUE(DeckSurface(deck, 7).flat());
}

Scenario Crowned() {
  core::Expected<Scenario> s =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml",
                   {{"deck.cross_slope", "0.02"},
                    {"deck.crown_y_m", "0.8"},
                    {"deck.grade", "0.015"},
                    {"trajectory.tilt_jitter_deg", "0"}});
  return s.value();
}

// The cart rides the surface: its GPR origin on it, its wheels' plane tilted
// by the crown's slope (roll) and the grade (pitch).
TEST(DeckSurface, TheCartAndItsGprOriginFollowTheSurface) {
  const Scenario s = Crowned();
  const CartMotion motion(s);
  const DeckSurface surface(s.deck, s.seed);
  for (double t : {2.0, 4.0, 6.0}) {
    const core::Rigid3d pose = motion.DeckFromGpr(t);
    const Eigen::Vector3d o = pose.translation;
    EXPECT_NEAR(o.z(), surface.Height(o.x(), o.y()), 1e-12);
    const Eigen::Vector3d up = pose.RotationMatrix().col(2);
    // Heading about +x, the lane right of the crown line (y < 0.8): the deck
    // falls towards -y, so up leans towards -y; the grade leans it to -x.
    // (Heading within a few degrees of +x: the wander's.)
    EXPECT_NEAR(up.y() / up.z(), -0.02, 0.002) << "t " << t;
    EXPECT_NEAR(up.x() / up.z(), -0.015, 0.002) << "t " << t;
  }
}

// Plates rest on the tangent plane under their centre.
TEST(DeckSurface, PlatesRestOnTheDeck) {
  const Scenario s = Crowned();
  const World world(s);
  for (const Plate& p : world.plates()) {
    for (const Eigen::Vector3d& c : p.TopCorners()) {
      const double below = c.z() - p.thickness_m;
      EXPECT_NEAR(below, world.surface().Height(c.x(), c.y()), 2e-4);
    }
  }
}

}  // namespace
}  // namespace trisense::sim
