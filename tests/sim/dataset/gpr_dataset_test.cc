// The GPR half of a simulated dataset, checked through its files: line.dzt,
// rig.yaml, truth/gpr_scans.csv, truth/tssm.csv and truth/truth.json.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/gpr/processing.h"
#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/rig.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::sim {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(GprDataset, DztMatchesTheScenarioAndTheTruth) {
  const fs::path out = SimulateOnce("straight_line", "gpr_straight", 2);
  const Scenario s =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml", {}).value();
  const core::DztFile dzt = core::ReadDzt(out / "dataset/gpr/line.dzt").value();
  EXPECT_FLOAT_EQ(dzt.headers[0].rhf_spm, static_cast<float>(s.gpr.scans_per_m));
  EXPECT_EQ(dzt.headers[0].rh_nsamp, s.gpr.samples);
  EXPECT_EQ(dzt.headers[0].rh_bits, s.gpr.bits);
  EXPECT_FLOAT_EQ(dzt.headers[0].rhf_range, static_cast<float>(s.gpr.range_ns));
  EXPECT_FLOAT_EQ(dzt.headers[0].rhf_epsr, static_cast<float>(s.deck.eps_r));
  const core::CsvTable scans =
      core::CsvTable::Read(out / "truth/gpr_scans.csv", {"j", "l_m", "s_m", "x_m", "y_m", "z_m"})
          .value();
  EXPECT_EQ(static_cast<int>(scans.rows()), dzt.scans());
  // Scan j is taken at encoder distance j / spm; with the scale error the
  // true path length falls short of it by about that error.
  const size_t last = scans.rows() - 1;
  EXPECT_DOUBLE_EQ(*scans.Double(last, "l_m"), static_cast<double>(last) / s.gpr.scans_per_m);
  EXPECT_NEAR(*scans.Double(last, "s_m") * (1 + s.encoder.scale_error), *scans.Double(last, "l_m"),
              0.05);
  // User marks every metre of encoder distance.
  ASSERT_GE(dzt.marks.size(), 3u);
  EXPECT_EQ(dzt.marks[1], static_cast<int>(s.gpr.scans_per_m));
}

// The plate bars of the radargram start and end within one scan of the true
// crossings in truth/tssm.csv. The bars are found the way the FDTD reference
// measures them: early-time energy after removing the bare deck's mean trace,
// crossing half its on-plate level.
TEST(GprDataset, PlateBarsStartAndEndAtTheTrueCrossings) {
  const fs::path out = SimulateOnce("straight_line", "gpr_straight", 2);
  const core::DztFile dzt = core::ReadDzt(out / "dataset/gpr/line.dzt").value();
  const core::Bscan b = core::ToBscan(dzt);
  const core::CsvTable tssm = core::CsvTable::Read(out / "truth/tssm.csv", {"p", "l_m"}).value();
  ASSERT_EQ(tssm.rows(), 4u);
  const double spm = dzt.headers[0].rhf_spm;
  // Bare deck: the first 40 scans, before the first plate.
  std::vector<double> mean(b.samples, 0.0);
  for (int j = 0; j < 40; ++j) {
    for (int k = 0; k < b.samples; ++k) mean[k] += b.At(j, k) / 40.0;
  }
  const double t0 = 0.8;  // gpr.time_zero_ns of the scenario
  const int k0 = static_cast<int>((t0 - 0.4) / b.dt_ns),
            k1 = static_cast<int>((t0 + 0.8) / b.dt_ns);
  std::vector<double> energy(b.scans, 0.0);
  for (int j = 0; j < b.scans; ++j) {
    for (int k = k0; k <= k1; ++k) energy[j] += std::pow(b.At(j, k) - mean[k], 2);
  }
  for (size_t p = 0; p < tssm.rows(); p += 2) {
    const double j_in = *tssm.Double(p, "l_m") * spm;
    const double j_out = *tssm.Double(p + 1, "l_m") * spm;
    std::vector<double> inside(energy.begin() + static_cast<int>(j_in) + 40,
                               energy.begin() + static_cast<int>(j_out) - 40);
    std::sort(inside.begin(), inside.end());
    const double half = 0.5 * inside[inside.size() / 2];
    const auto crossing = [&](double around) {
      for (int j = static_cast<int>(around) - 30; j < static_cast<int>(around) + 30; ++j) {
        if ((energy[j] < half) != (energy[j + 1] < half))
          return j + (half - energy[j]) / (energy[j + 1] - energy[j]);
      }
      return -1e9;
    };
    const double found_in = crossing(j_in);
    const double found_out = crossing(j_out);
    std::printf("plate bar %zu: starts at scan %.2f (truth %.2f), ends at %.2f (truth %.2f)\n",
                p / 2, found_in, j_in, found_out, j_out);
    EXPECT_NEAR(found_in, j_in, 1.0);
    EXPECT_NEAR(found_out, j_out, 1.0);
  }
}

TEST(GprDataset, TruthSummaryHasTheWheelOnlyErrorOfEq12) {
  const fs::path out = SimulateOnce("straight_line", "gpr_straight", 2);
  const nlohmann::json t = ReadJson(out / "truth/truth.json");
  const core::CsvTable tssm =
      core::CsvTable::Read(out / "truth/tssm.csv", {"p", "x_m", "y_m", "l_m", "s_m"}).value();
  ASSERT_EQ(t["span"]["p_first"].get<int>(), 1);
  ASSERT_EQ(t["span"]["p_last"].get<int>(), 4);
  const double dx = *tssm.Double(3, "x_m") - *tssm.Double(0, "x_m");
  const double dy = *tssm.Double(3, "y_m") - *tssm.Double(0, "y_m");
  const double d_gt = std::hypot(dx, dy);
  EXPECT_NEAR(t["d_gt_m"].get<double>(), d_gt, 1e-9);
  EXPECT_NEAR(t["d_gt_path_m"].get<double>(), *tssm.Double(3, "s_m") - *tssm.Double(0, "s_m"),
              1e-9);
  EXPECT_GT(t["d_gt_path_m"].get<double>(),
            d_gt);  // the wander makes the path longer than the line
  const double l_span = *tssm.Double(3, "l_m") - *tssm.Double(0, "l_m");
  EXPECT_NEAR(t["e_wheel_m"].get<double>(), std::abs(l_span - d_gt), 1e-9);
  EXPECT_NEAR(t["e_wheel_pct"].get<double>(), 100 * std::abs(l_span - d_gt) / d_gt, 1e-9);
  EXPECT_NEAR(t["e_max_m"].get<double>(), 0.02 * l_span, 1e-9);
  double slips = 0.0;
  for (const auto& e : t["slips"]) slips += e["magnitude_m"].get<double>();
  EXPECT_NEAR(t["slip_sum_m"].get<double>(), slips, 1e-12);
}

// The idealised world's rig.yaml is the true extrinsic; with the error asked,
// it is off by it.
TEST(GprDataset, RigCarriesTheCalibrationErrorAsked) {
  const fs::path exact =
      SimulateOnce("straight_line", "gpr_ideal", 2,
                   {{"camera.width_px", "64"}, {"camera.height_px", "48"}}, true);
  const fs::path off = SimulateOnce("straight_line", "gpr_calib_error", 2,
                                    {{"rig.calib_error_m", "0.01"},
                                     {"rig.calib_error_deg", "0.5"},
                                     {"camera.width_px", "64"},
                                     {"camera.height_px", "48"}});
  const nlohmann::json t = ReadJson(exact / "truth/truth.json");
  const auto truth_t = t["T_cam_from_gpr_true"]["translation_m"].get<std::vector<double>>();
  const core::Rig a = core::ReadRig(exact / "dataset/rig.yaml").value();
  const core::Rig b = core::ReadRig(off / "dataset/rig.yaml").value();
  EXPECT_NEAR(
      (a.cam_from_gpr.translation - Eigen::Vector3d(truth_t[0], truth_t[1], truth_t[2])).norm(),
      0.0, 1e-12);
  const double dt = (b.cam_from_gpr.translation - a.cam_from_gpr.translation).norm();
  EXPECT_GT(dt, 0.001);
  EXPECT_LT(dt, 0.06);
  EXPECT_GT(b.cam_from_gpr.rotation.angularDistance(a.cam_from_gpr.rotation), 1e-4);
  ASSERT_EQ(a.landmarks.plate_types.size(), 1u);
  EXPECT_DOUBLE_EQ(a.landmarks.plate_types[0].length_m, 0.6);
}

}  // namespace
}  // namespace trisense::sim
