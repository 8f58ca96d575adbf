// The GPR plan over a synthetic grid of bars (the simulator's fast GPR model
// over a world that holds only these bars): the migrated picks stand where
// the bars are, at their depth, one per bar and lane; the plan view's energy
// peaks over the bars along each lane; the deck no lane passed has no data.
#include "core/plans/gpr_plan.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/gpr/display_chain.h"
#include "sim/gpr/gpr_model.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace trisense::core {
namespace {

constexpr double kBarDepthM = 0.06;
constexpr double kLaneY[2] = {-0.25, 0.3};

struct Survey {
  DztFile dzt;
  std::vector<FusedScan> scans;
  std::vector<double> bar_x;
};

// Two lanes over the bars, out along +x and back along -x.
Survey Simulate() {
  Expected<sim::Scenario> s =
      sim::LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/ideal.yaml", {});
  TS_CHECK(s.ok()) << s.status().message();
  Survey out;
  std::vector<sim::RebarBar> bars;
  // Irregular spacing, so that a pick one bar off is not right by chance.
  for (int k = 0; k < 12; ++k) {
    out.bar_x.push_back(1.0 + 0.23 * k + 0.03 * std::sin(1.7 * k));
    bars.push_back({false, out.bar_x.back(), kBarDepthM, 0.016});
  }
  for (double y : {-0.5, 0.0, 0.5}) bars.push_back({true, y, kBarDepthM + 0.016, 0.016});
  const sim::World world(*s, bars);
  const sim::GprModel model(s->gpr, world);
  std::vector<sim::AntennaPose> poses;
  const double step = 1.0 / s->gpr.scans_per_m;
  double l = 0.0;
  for (int lane = 0; lane < 2; ++lane) {
    const double heading = lane == 0 ? 0.0 : M_PI;
    for (double a = 0.0; a <= 3.6; a += step, l += step) {
      const double x = lane == 0 ? 0.6 + a : 4.2 - a;
      poses.push_back({{x, kLaneY[lane]}, heading});
      FusedScan f;
      f.scan.j = static_cast<int>(out.scans.size());
      f.scan.l_m = l;
      f.scan.world_from_gpr =
          Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ())),
                  Eigen::Vector3d(x, kLaneY[lane], 0.0));
      out.scans.push_back(f);
    }
  }
  Radargram r;
  r.samples = s->gpr.samples;
  r.scans = static_cast<int>(poses.size());
  r.data = model.BScan(poses, 7, 1);
  DztHeader h;
  h.rh_nsamp = s->gpr.samples;
  h.rh_bits = s->gpr.bits;
  h.rh_zero = 0x8000;
  h.rhf_spm = static_cast<float>(s->gpr.scans_per_m);
  h.rhf_range = static_cast<float>(s->gpr.range_ns);
  h.rhf_epsr = static_cast<float>(s->deck.eps_r);
  h.rh_antname = "1600MHz";
  out.dzt.headers = {h};
  out.dzt.channels = {std::move(r)};
  return out;
}

class GprPlanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    survey_ = new Survey(Simulate());
    DisplayChain chain;
    chain.tpow = 0.0;
    Expected<Bscan> b = ProcessForDisplay(survey_->dzt, 0, chain);
    ASSERT_TRUE(b.ok()) << b.status().message();
    Expected<PlanFrame> frame = PlanFrameOf(survey_->scans);
    ASSERT_TRUE(frame.ok());
    plan_ = new PlanFrame(*frame);
    const PlanExtent extent{-1.0, 5.0, -1.6, 1.6};
    result_ = new GprPlan(MakeGprPlan(*b, survey_->scans, *plan_, survey_->dzt.headers[0].rhf_epsr,
                                      0.02, extent, 0.01, {}));
  }
  static void TearDownTestSuite() {
    delete survey_;
    delete plan_;
    delete result_;
  }
  // A plan point in the deck (here W).
  static Eigen::Vector2d InDeck(const Eigen::Vector2d& xy) {
    return (plan_->world_from_plan * Eigen::Vector3d(xy.x(), xy.y(), 0.0)).head<2>();
  }
  static Survey* survey_;
  static PlanFrame* plan_;
  static GprPlan* result_;
};
Survey* GprPlanTest::survey_ = nullptr;
PlanFrame* GprPlanTest::plan_ = nullptr;
GprPlan* GprPlanTest::result_ = nullptr;

TEST_F(GprPlanTest, FindsTheTwoLanesAndTheMatDepth) {
  ASSERT_EQ(result_->lanes.size(), 2u);
  EXPECT_NE(result_->lanes[0].direction, result_->lanes[1].direction);
  EXPECT_NEAR(result_->top_mat_depth_m, kBarDepthM, 0.005);
}

TEST_F(GprPlanTest, PicksStandOnTheBars) {
  std::vector<std::vector<int>> found(2, std::vector<int>(survey_->bar_x.size(), 0));
  for (const RebarPick& p : result_->picks) {
    const Eigen::Vector2d d = InDeck(p.xy);
    size_t nearest = 0;
    for (size_t b = 1; b < survey_->bar_x.size(); ++b)
      if (std::abs(d.x() - survey_->bar_x[b]) < std::abs(d.x() - survey_->bar_x[nearest]))
        nearest = b;
    EXPECT_NEAR(d.x(), survey_->bar_x[nearest], 0.005) << "pick at x " << d.x();
    EXPECT_NEAR(d.y(), kLaneY[p.lane], 0.005);
    EXPECT_NEAR(p.depth_m, kBarDepthM, 0.005);
    ASSERT_GE(p.lane, 0);
    ASSERT_LT(p.lane, 2);
    ++found[p.lane][nearest];
  }
  for (int lane = 0; lane < 2; ++lane)
    for (size_t b = 0; b < survey_->bar_x.size(); ++b)
      EXPECT_EQ(found[lane][b], 1) << "lane " << lane << " bar " << b;
}

TEST_F(GprPlanTest, TheSliceHasItsBarsWhereTheGridIs) {
  const GprPlan& g = *result_;
  const auto cell = [&](double x, double y) {
    // Deck (W) point -> plan cell.
    const Eigen::Vector3d p = plan_->plan_from_world * Eigen::Vector3d(x, y, 0.0);
    const int i = static_cast<int>(std::floor((p.x() - g.extent.min_x) / g.cell_m));
    const int j = static_cast<int>(std::floor((g.extent.max_y - p.y()) / g.cell_m));
    EXPECT_TRUE(i >= 0 && j >= 0 && i < g.width && j < g.height) << x << ", " << y;
    if (i < 0 || j < 0 || i >= g.width || j >= g.height) return 0.0f;
    return g.energy[static_cast<size_t>(j) * g.width + i];
  };
  for (double y : kLaneY) {
    for (double bx : survey_->bar_x) {
      // The bar's cell stands above the cells midway to its neighbours.
      EXPECT_GT(cell(bx, y), 3.0 * cell(bx + 0.1, y)) << "bar at " << bx << ", lane y " << y;
      EXPECT_GT(cell(bx, y), 3.0 * cell(bx - 0.1, y)) << "bar at " << bx << ", lane y " << y;
    }
  }
  // No lane passed there: no data.
  EXPECT_TRUE(std::isnan(cell(2.0, 1.0)));
  EXPECT_TRUE(std::isnan(cell(2.0, 0.02)));
  EXPECT_FALSE(std::isnan(cell(2.0, kLaneY[0])));
}

}  // namespace
}  // namespace trisense::core
