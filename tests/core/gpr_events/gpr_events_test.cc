// The plate bars found in simulated radargrams start and end within one scan
// of the true crossings in truth/tssm.csv: straight_line (one pass),
// paper_bridge (three passes, U-turns, slips, twelve edges) and a 0.9 GHz
// antenna 50 mm up, with the edge offset the antenna's footprint gives. The
// camera is rendered at a token rate and size; the GPR does not depend on it.
#include "core/gpr_events/gpr_events.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/rig.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

const std::vector<sim::Override> kFewFrames = {
    {"camera.fps", "0.2"}, {"camera.width_px", "64"}, {"camera.height_px", "48"}};

// The edge offset of the dataset's antenna: rig.yaml's geometry, the DZT
// header's frequency and permittivity.
double DatasetEdgeOffset(const fs::path& out, const DztFile& dzt) {
  const Rig rig = ReadRig(out / "dataset/rig.yaml").value();
  EXPECT_TRUE(rig.gpr_antenna.has_value());
  const DztHeader& h = dzt.headers[0];
  return BarEdgeOffsetM({DztAntennaFrequencyGhz(h), h.rhf_epsr, rig.gpr_antenna->height_m,
                         rig.gpr_antenna->tx_rx_offset_m});
}

// The largest distance, in scans, of a bar's end from its true crossing.
double ExpectBarsAtTheTrueCrossings(const fs::path& out, bool corrected = true) {
  const Expected<DztFile> dzt = ReadDzt(out / "dataset/gpr/line.dzt");
  EXPECT_TRUE(dzt.ok()) << dzt.status().message();
  if (!dzt.ok()) return INFINITY;
  const Expected<GprEvents> events =
      DetectPlateBars(*dzt, GprEventOptions(), corrected ? DatasetEdgeOffset(out, *dzt) : 0.0);
  EXPECT_TRUE(events.ok()) << events.status().message();
  if (!events.ok()) return INFINITY;
  const CsvTable tssm = CsvTable::Read(out / "truth/tssm.csv", {"p", "l_m"}).value();
  EXPECT_EQ(events->bars.size() * 2, tssm.rows());
  if (events->bars.size() * 2 != tssm.rows()) return INFINITY;
  const double spm = dzt->headers[0].rhf_spm;
  double worst = 0.0;
  for (size_t b = 0; b < events->bars.size(); ++b) {
    const PlateBar& bar = events->bars[b];
    const double start = *tssm.Double(2 * b, "l_m") * spm,
                 end = *tssm.Double(2 * b + 1, "l_m") * spm;
    if (corrected) {
      EXPECT_NEAR(bar.start_scan, start, 1.0) << "bar " << b;
      EXPECT_NEAR(bar.end_scan, end, 1.0) << "bar " << b;
    }
    EXPECT_NEAR(bar.start_m, bar.start_scan / spm, 1e-9);
    worst = std::max({worst, std::abs(bar.start_scan - start), std::abs(bar.end_scan - end)});
  }
  std::printf("%zu bars, worst end %.2f scans from the truth%s\n", events->bars.size(), worst,
              corrected ? "" : " (uncorrected)");
  return worst;
}

TEST(DetectPlateBars, StraightLine) {
  ExpectBarsAtTheTrueCrossings(
      sim::SimulateOnce("straight_line", "events_straight", 0, kFewFrames));
}

TEST(DetectPlateBars, PaperBridge) {
  ExpectBarsAtTheTrueCrossings(sim::SimulateOnce("paper_bridge", "events_paper", 0, kFewFrames));
}

// Another antenna: the footprint is twice as wide and its bars' half-energy
// ends lie inside the edges. Corrected they are within a scan of the truth;
// taken as they are, more than two scans off.
TEST(DetectPlateBars, ALowerFrequencyAntennaHigherUp) {
  std::vector<sim::Override> o = kFewFrames;
  o.push_back({"gpr.center_freq_ghz", "0.9"});
  o.push_back({"gpr.antenna_height_m", "0.05"});
  o.push_back({"gpr.tx_rx_offset_m", "0.05"});
  o.push_back({"deck.eps_r", "5.5"});
  const fs::path out = sim::SimulateOnce("straight_line", "events_900mhz", 0, o);
  ExpectBarsAtTheTrueCrossings(out);
  EXPECT_GT(ExpectBarsAtTheTrueCrossings(out, false), 1.5);
}

// The offset against the FDTD reference at 1.6 GHz, 20 mm up, eps_r 7,
// 30 mm Tx-Rx (../shared/data/gprmax/meta.json: 1.3 mm outside the edge).
TEST(BarEdgeOffsetM, MatchesTheFdtdReference) {
  EXPECT_NEAR(BarEdgeOffsetM({1.6, 7.0, 0.02, 0.03}), 0.0013, 0.001);
  // Higher up, a wider footprint: its half-energy point moves inside.
  EXPECT_LT(BarEdgeOffsetM({1.6, 7.0, 0.10, 0.03}), BarEdgeOffsetM({1.6, 7.0, 0.02, 0.03}));
  EXPECT_LT(BarEdgeOffsetM({0.9, 5.5, 0.05, 0.05}), -0.004);
}

TEST(DetectPlateBars, BareDeckHasNoBars) {
  // The plates moved aside, off the cart's line: rebar, slab and noise alone make no bar.
  std::vector<sim::Override> bare = kFewFrames;
  bare.push_back({"landmarks.0.y_m", "1.2"});
  bare.push_back({"landmarks.1.y_m", "-1.2"});
  const fs::path out = sim::SimulateOnce("straight_line", "events_bare", 0, bare);
  const DztFile dzt = ReadDzt(out / "dataset/gpr/line.dzt").value();
  EXPECT_TRUE(DetectPlateBars(dzt, GprEventOptions(), 0.0)->bars.empty());
}

}  // namespace
}  // namespace trisense::core
