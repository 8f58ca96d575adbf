// The deck plans end to end on a simulated survey whose fused poses are the
// truth's: the mosaic matches the true orthophoto to a couple of pixels, a
// known shift of the camera poses shows up as that shift, the picks stand on
// the top mat's bars; and the plans are made without the truth.
#include "core/plans/plans.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"
#include "eval/plan_scores/plan_scores.h"
#include "sim/dataset/simulate.h"
#include "sim/scenario/scenario.h"
#include "tests/test_util.h"

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

// One pass of the idealised bridge at 320 x 240, simulated once.
const fs::path& Survey() {
  static const fs::path dir = [] {
    const fs::path d = testing::TempDir("plans_survey");
    core::Expected<sim::Scenario> s = sim::LoadScenario(
        std::string(TRISENSE_SOURCE_DIR) + "/scenarios/ideal.yaml",
        {{"trajectory.passes", "1"}, {"camera.width_px", "320"}, {"camera.height_px", "240"}});
    TS_CHECK(s.ok()) << s.status().message();
    sim::SimulateOptions options;
    options.threads = 2;
    TS_CHECK(sim::Simulate(*s, d, options).ok());
    TS_CHECK(core::WriteTextFile(d / "scenario.resolved.yaml", sim::FormatScenario(*s)).ok());
    return d;
  }();
  return dir;
}

// A run folder over the survey whose fused/ is the truth: the camera poses
// moved by `shift` (deck frame), the GPR scans where they were (heading
// along their track, the deck's normal up), the plates' true outlines.
fs::path PerfectRun(const std::string& name, const Eigen::Vector3d& shift) {
  const fs::path run = testing::TempDir(name);
  for (const char* part : {"dataset", "truth"})
    fs::create_directory_symlink(Survey() / part, run / part);
  fs::copy_file(Survey() / "scenario.resolved.yaml", run / "scenario.resolved.yaml");
  fs::create_directory(run / "fused");
  core::Expected<std::vector<core::StampedPose>> cams =
      core::ReadTum(run / "truth" / "camera_poses.tum");
  TS_CHECK(cams.ok());
  for (core::StampedPose& p : *cams) p.world_from_sensor.translation += shift;
  TS_CHECK(core::WriteTum(run / "fused" / "camera_trajectory.tum", *cams).ok());
  core::Expected<core::CsvTable> t =
      core::CsvTable::Read(run / "truth" / "gpr_scans.csv", {"j", "l_m", "x_m", "y_m", "z_m"});
  TS_CHECK(t.ok());
  std::vector<Eigen::Vector3d> at;
  for (size_t r = 0; r < t->rows(); ++r)
    at.push_back({*t->Double(r, "x_m"), *t->Double(r, "y_m"), *t->Double(r, "z_m")});
  core::CsvWriter csv(
      {"j", "l_m", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw", "posed", "sigma_m"});
  for (size_t r = 0; r < at.size(); ++r) {
    const Eigen::Vector3d d = at[std::min(r + 20, at.size() - 1)] - at[r >= 20 ? r - 20 : 0];
    const Eigen::Quaterniond q(
        Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ()));
    csv.Add(*t->Integer(r, "j"))
        .Add(*t->Double(r, "l_m"))
        .Add(at[r].x())
        .Add(at[r].y())
        .Add(at[r].z());
    csv.Add(q.x()).Add(q.y()).Add(q.z()).Add(q.w()).Add(1).Add(0.0);
    csv.EndRow();
  }
  TS_CHECK(core::WriteTextFile(run / "fused" / "gpr_scans.csv", csv.text()).ok());
  return run;
}

json Scores(const fs::path& run, core::PlansSummary* summary) {
  core::Expected<core::PlansSummary> made =
      core::MakePlans(run / "dataset", run / "fused", run / "map");
  EXPECT_TRUE(made.ok()) << made.status().message();
  if (!made.ok()) return json();
  *summary = *made;
  core::Expected<json> s = ScorePlans(run);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? *s : json();
}

TEST(Plans, PerfectPosesMatchTheTrueOrthophoto) {
  core::PlansSummary made;
  const json s = Scores(PerfectRun("plans_perfect", Eigen::Vector3d::Zero()), &made);
  ASSERT_TRUE(made.surface);
  EXPECT_GT(s["map_mosaic_tiles"].get<int>(), 10);
  EXPECT_GE(s["map_mosaic_tiles_matched"].get<double>(), 0.9);
  EXPECT_LE(s["map_mosaic_shift_m"]["p95"].get<double>(), 2.0 * made.px_m);
  EXPECT_GT(s["map_surface_coverage"].get<double>(), 0.1);
  // The picks, with the true poses: on the bars, at their depth, all found.
  EXPECT_LE(s["map_pick_along_error_m"]["median"].get<double>(), 0.005);
  EXPECT_LE(s["map_pick_depth_error_m"]["median"].get<double>(), 0.005);
  EXPECT_GE(s["map_bars_found"].get<double>(), 0.95);
  EXPECT_LE(s["map_spurious_picks"].get<double>(), 0.05);
}

TEST(Plans, AKnownShiftOfThePosesIsMeasured) {
  const Eigen::Vector3d shift(0.03, -0.02, 0.0);
  core::PlansSummary made;
  const json s = Scores(PerfectRun("plans_shifted", shift), &made);
  ASSERT_TRUE(s.contains("map_mosaic_mean_shift_m"));
  EXPECT_GE(s["map_mosaic_tiles_matched"].get<double>(), 0.9);
  EXPECT_NEAR(s["map_mosaic_mean_shift_m"]["x"].get<double>(), shift.x(), made.px_m);
  EXPECT_NEAR(s["map_mosaic_mean_shift_m"]["y"].get<double>(), shift.y(), made.px_m);
  EXPECT_NEAR(s["map_mosaic_shift_m"]["median"].get<double>(), shift.norm(), made.px_m);
}

TEST(Plans, AreMadeWithoutTheTruthAndSayWhatTheyHold) {
  const fs::path run = PerfectRun("plans_no_truth", Eigen::Vector3d::Zero());
  fs::remove(run / "truth");
  core::Expected<core::PlansSummary> made =
      core::MakePlans(run / "dataset", run / "fused", run / "map");
  ASSERT_TRUE(made.ok()) << made.status().message();
  for (const char* f : {"surface.tif", "surface.png", "gpr_slice.tif", "gpr_slice.png",
                        "rebar_picks.csv", "plates.csv", "map.json"})
    EXPECT_TRUE(fs::exists(run / "map" / f)) << f;
  core::Expected<std::string> text = core::ReadTextFile(run / "map" / "map.json");
  ASSERT_TRUE(text.ok());
  const json m = json::parse(*text);
  EXPECT_EQ(m["surface"]["width"].get<int>(), made->width);
  EXPECT_EQ(m["lanes"].size(), 1u);
  EXPECT_EQ(m["gpr_slice"]["picks"].get<int>(), made->picks);
  const core::Expected<json> scored = ScorePlans(run);
  ASSERT_FALSE(scored.ok());
  EXPECT_NE(scored.status().message().find("no truth"), std::string::npos);
}

TEST(Plans, ABadFusedFolderIsOneLineAndLeavesNoMap) {
  const fs::path run = PerfectRun("plans_bad", Eigen::Vector3d::Zero());
  ASSERT_TRUE(core::WriteTextFile(run / "fused" / "gpr_scans.csv", "j,l_m\n0,0\n").ok());
  core::Expected<core::PlansSummary> made =
      core::MakePlans(run / "dataset", run / "fused", run / "map");
  ASSERT_FALSE(made.ok());
  EXPECT_NE(made.status().message().find("gpr_scans.csv"), std::string::npos);
  EXPECT_EQ(made.status().message().find('\n'), std::string::npos);
  EXPECT_FALSE(fs::exists(run / "map"));
}

}  // namespace
}  // namespace trisense::eval
