// GPR plate bars matched to camera traversals in order: all present; a bar
// the GPR missed next to a spurious bar; a traversal the camera missed next
// to a spurious one. The rest keep their partners in every case.
#include "core/correspondence/correspondence.h"

#include <gtest/gtest.h>

namespace trisense::core {
namespace {

using Eigen::Vector3d;

// A straight metric track, frames every 5 cm from x = 0 to 10 m.
std::vector<Vector3d> Track() {
  std::vector<Vector3d> g;
  for (int k = 0; k <= 200; ++k) g.push_back({0.05 * k, 0, 0});
  return g;
}

Crossing At(int plate, double x, bool entering) {
  Crossing c;
  c.plate = plate;
  c.k = static_cast<int>(x / 0.05);
  c.fraction = x / 0.05 - c.k;
  c.entering = entering;
  return c;
}

// Plates 0.6 m long at x = 1, 4 and 7.
const double kPlateX[3] = {1.0, 4.0, 7.0};

std::vector<Crossing> Crossings(const std::vector<int>& plates) {
  std::vector<Crossing> out;
  for (int p : plates) {
    out.push_back(At(p, kPlateX[p], true));
    out.push_back(At(p, kPlateX[p] + 0.6, false));
  }
  return out;
}

// The encoder reads 20 m at x = 0 and over-counts by 1 %.
PlateBar Bar(double x, double length) {
  PlateBar b;
  b.start_m = 20.0 + 1.01 * x;
  b.end_m = 20.0 + 1.01 * (x + length);
  b.start_scan = b.start_m * 390.0;
  b.end_scan = b.end_m * 390.0;
  return b;
}

// The plate each matched pair's crossings belong to, and that its encoder
// readings are the bar's (start with the entering edge, end with the leaving one).
std::vector<int> MatchedPlates(const CorrespondenceResult& r, const std::vector<PlateBar>& bars) {
  std::vector<int> plates;
  for (size_t i = 0; i + 1 < r.tssms.size(); i += 2) {
    const Tssm& in = r.tssms[i];
    const Tssm& out = r.tssms[i + 1];
    EXPECT_EQ(in.p, static_cast<int>(i) + 1);
    EXPECT_TRUE(in.crossing.entering);
    EXPECT_FALSE(out.crossing.entering);
    EXPECT_EQ(in.crossing.plate, out.crossing.plate);
    bool found = false;
    for (const PlateBar& b : bars)
      found |= b.start_m == in.l_m && b.end_m == out.l_m && b.start_scan == in.scan;
    EXPECT_TRUE(found) << "TSSM " << in.p << " does not carry a bar's readings";
    plates.push_back(in.crossing.plate);
  }
  return plates;
}

TEST(MatchEvents, AllEventsPresent) {
  const std::vector<PlateBar> bars = {Bar(1.0, 0.6), Bar(4.0, 0.6), Bar(7.0, 0.6)};
  const CorrespondenceResult r = MatchEvents(bars, Crossings({0, 1, 2}), Track(), 1.0);
  EXPECT_EQ(r.matched, 3);
  EXPECT_EQ(MatchedPlates(r, bars), (std::vector<int>{0, 1, 2}));
  // The bar of plate 1 is matched to plate 1's traversal.
  EXPECT_DOUBLE_EQ(r.tssms[2].l_m, bars[1].start_m);
}

TEST(MatchEvents, DroppedBarAndSpuriousBar) {
  // The GPR missed plate 1 and saw a plate-sized bar at x = 5.5.
  const std::vector<PlateBar> bars = {Bar(1.0, 0.6), Bar(5.5, 0.6), Bar(7.0, 0.6)};
  const CorrespondenceResult r = MatchEvents(bars, Crossings({0, 1, 2}), Track(), 1.0);
  EXPECT_EQ(r.bars, 3);
  EXPECT_EQ(r.traversals, 3);
  EXPECT_EQ(r.matched, 2);
  EXPECT_EQ(MatchedPlates(r, bars), (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(r.tssms[2].l_m, bars[2].start_m);
}

TEST(MatchEvents, DroppedTraversalAndSpuriousTraversal) {
  // The camera missed plate 1 and found a plate (id 7) at x = 5.5 the GPR did not see.
  std::vector<Crossing> crossings = Crossings({0});
  crossings.push_back(At(7, 5.5, true));
  crossings.push_back(At(7, 6.1, false));
  for (const Crossing& c : Crossings({2})) crossings.push_back(c);
  const std::vector<PlateBar> bars = {Bar(1.0, 0.6), Bar(4.0, 0.6), Bar(7.0, 0.6)};
  const CorrespondenceResult r = MatchEvents(bars, crossings, Track(), 1.0);
  EXPECT_EQ(r.matched, 2);
  EXPECT_EQ(MatchedPlates(r, bars), (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(r.tssms[0].l_m, bars[0].start_m);
  EXPECT_DOUBLE_EQ(r.tssms[2].l_m, bars[2].start_m);
}

TEST(MatchEvents, LengthsThatDisagreeAreNotMatched) {
  // A 0.2 m bar is not a 0.6 m plate.
  const std::vector<PlateBar> bars = {Bar(1.0, 0.2)};
  EXPECT_EQ(MatchEvents(bars, Crossings({0}), Track(), 1.0).matched, 0);
}

TEST(MatchEvents, NoEventsNoMatches) {
  EXPECT_EQ(MatchEvents({}, Crossings({0, 1}), Track(), 1.0).matched, 0);
  EXPECT_EQ(MatchEvents({Bar(1.0, 0.6)}, {}, Track(), 1.0).matched, 0);
}

}  // namespace
}  // namespace trisense::core
