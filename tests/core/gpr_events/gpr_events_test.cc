// The plate bars found in simulated radargrams start and end within one scan
// of the true crossings in truth/tssm.csv: straight_line (one pass) and
// paper_bridge (three passes, U-turns, slips, twelve edges). The camera is
// rendered at a token rate and size; the GPR does not depend on it.
#include "core/gpr_events/gpr_events.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

const std::vector<sim::Override> kFewFrames = {
    {"camera.fps", "0.2"}, {"camera.width_px", "64"}, {"camera.height_px", "48"}};

void ExpectBarsAtTheTrueCrossings(const fs::path& out) {
  const Expected<DztFile> dzt = ReadDzt(out / "dataset/gpr/line.dzt");
  ASSERT_TRUE(dzt.ok()) << dzt.status().message();
  const Expected<GprEvents> events = DetectPlateBars(*dzt, GprEventOptions());
  ASSERT_TRUE(events.ok()) << events.status().message();
  const CsvTable tssm = CsvTable::Read(out / "truth/tssm.csv", {"p", "l_m"}).value();
  ASSERT_EQ(events->bars.size() * 2, tssm.rows());
  const double spm = dzt->headers[0].rhf_spm;
  double worst = 0.0;
  for (size_t b = 0; b < events->bars.size(); ++b) {
    const PlateBar& bar = events->bars[b];
    const double start = *tssm.Double(2 * b, "l_m") * spm,
                 end = *tssm.Double(2 * b + 1, "l_m") * spm;
    EXPECT_NEAR(bar.start_scan, start, 1.0) << "bar " << b;
    EXPECT_NEAR(bar.end_scan, end, 1.0) << "bar " << b;
    EXPECT_NEAR(bar.start_m, bar.start_scan / spm, 1e-9);
    worst = std::max({worst, std::abs(bar.start_scan - start), std::abs(bar.end_scan - end)});
  }
  std::printf("%zu bars, worst end %.2f scans from the truth\n", events->bars.size(), worst);
}

TEST(DetectPlateBars, StraightLine) {
  ExpectBarsAtTheTrueCrossings(
      sim::SimulateOnce("straight_line", "events_straight", 0, kFewFrames));
}

TEST(DetectPlateBars, PaperBridge) {
  ExpectBarsAtTheTrueCrossings(sim::SimulateOnce("paper_bridge", "events_paper", 0, kFewFrames));
}

TEST(DetectPlateBars, BareDeckHasNoBars) {
  // The plates moved aside, off the cart's line: rebar, slab and noise alone make no bar.
  std::vector<sim::Override> bare = kFewFrames;
  bare.push_back({"landmarks.0.y_m", "1.2"});
  bare.push_back({"landmarks.1.y_m", "-1.2"});
  const fs::path out = sim::SimulateOnce("straight_line", "events_bare", 0, bare);
  const DztFile dzt = ReadDzt(out / "dataset/gpr/line.dzt").value();
  EXPECT_TRUE(DetectPlateBars(dzt, GprEventOptions())->bars.empty());
}

}  // namespace
}  // namespace trisense::core
