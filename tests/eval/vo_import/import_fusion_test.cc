// The fusion on external-SLAM imports made from trisense's own VO, in the
// shapes keyframe SLAM systems export: full observations, keyframe
// observations only (every 5th frame), a trajectory alone, a late start and
// a gap. Over several seeds the eq. (10) optimisation must take steps where
// it has observations and leave e_tri no worse on average than the scale
// stage did (a paired t-test over the seeds); the reports must name what the
// import lacked. The true camera poses, imported as a trajectory alone, go
// through the same test.
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <map>

#include "core/fusion/fusion_options.h"
#include "core/io/csv.h"
#include "core/vo/vo_dataset.h"
#include "tests/cli_runner.h"
#include "tests/eval/vo_import/import_builder.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::testing {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr int kSeeds[] = {61, 62, 63, 64, 65};
// An encoder without a scale error: without the plate size the fused scale
// is the encoder's, so its scale error would be a floor under every stage
// and hide what the optimisation does.
const std::string kEncoder = " --set encoder.scale_error=0";

struct Outcome {
  json fusion, metrics;
  int code = -1;
};

// Simulates straight_line for `seed` (640x480) in the idealised world (the
// optimiser's properties, with an exact calibration) and runs trisense's VO
// on it once.
struct Survey {
  fs::path run;
  core::VoResult vo;
  explicit Survey(int seed) {
    run = TempDir("import_" + std::to_string(seed)) / "run";
    const CliResult r =
        RunCli("simulate " + sim::IdealisedScenarioFile("straight_line") + " --out " +
               run.string() + " --seed " + std::to_string(seed) + kEncoder);
    EXPECT_EQ(r.code, 0) << r.err;
    core::Expected<core::VoResult> v = core::RunVisualOdometry(run / "dataset", core::VoOptions());
    EXPECT_TRUE(v.ok()) << v.status().message();
    if (v.ok()) vo = std::move(*v);
  }
  // Fuses the import of `shape` beside the truth and scores it.
  // `shape.from_truth`: the true camera poses (metric, deck frame) as the trajectory.
  Outcome Fuse(const std::string& name, const ImportShape& shape, bool from_truth = false) const {
    const fs::path dir = run.parent_path() / name;
    if (from_truth) {
      fs::create_directories(dir / "import");
      fs::copy_file(run / "truth" / "camera_poses.tum", dir / "import" / "trajectory.tum");
    } else {
      WriteImport(vo, shape, dir / "import");
    }
    fs::create_directory_symlink(run / "truth", dir / "truth");
    Outcome o;
    CliResult r = RunCli("fuse " + (run / "dataset").string() + " --out " + dir.string() +
                         " --vo-import " + (dir / "import").string());
    o.code = r.code;
    if (fs::exists(dir / "fused" / "fusion.json"))
      o.fusion = ReadJsonFile(dir / "fused" / "fusion.json");
    r = RunCli("evaluate " + dir.string());
    if (fs::exists(dir / "metrics.json")) o.metrics = ReadJsonFile(dir / "metrics.json");
    return o;
  }
};

// Whether any eq. (10) solve lowered its cost.
bool OptimisationStepped(const json& fusion) {
  for (const json& round : fusion["stages"]["optimize"]["rounds"]) {
    for (const json& solve : round["solves"]) {
      if (solve["final_cost"].get<double>() < solve["initial_cost"].get<double>() * (1 - 1e-9))
        return true;
    }
  }
  return false;
}

TEST(ImportFusion, OptimisationStepsAndDoesNoHarmForEveryShape) {
  const std::map<std::string, ImportShape> shapes = {
      {"full", {true, 1, 0, -1, -1}},
      {"keyframes", {true, 5, 0, -1, -1}},
      {"trajectory", {false, 1, 0, -1, -1}},
      {"truth", {false, 1, 0, -1, -1}},  // the true poses, a trajectory alone
  };
  std::map<std::string, std::vector<double>> scale, resynced;
  for (int seed : kSeeds) {
    const Survey survey(seed);
    for (const auto& [name, shape] : shapes) {
      const Outcome o = survey.Fuse(name, shape, name == "truth");
      ASSERT_EQ(o.code, 0) << name << " seed " << seed << ": " << o.fusion.value("reason", "");
      EXPECT_TRUE(OptimisationStepped(o.fusion)) << name << " seed " << seed;
      const json& by_stage = o.metrics["e_tri_pct_by_stage"];
      scale[name].push_back(by_stage["scale"].get<double>());
      resynced[name].push_back(by_stage["resynced"].get<double>());
      int relative = 0;
      for (const json& round : o.fusion["stages"]["optimize"]["rounds"])
        relative = std::max(relative, round["solves"][0]["relative_terms"].get<int>());
      std::printf(
          "%-10s seed %d: e_tri_pct scale %.3f optimized %.3f resynced %.3f (%d between-frame "
          "terms)\n",
          name.c_str(), seed, by_stage["scale"].get<double>(), by_stage["optimized"].get<double>(),
          by_stage["resynced"].get<double>(), relative);
    }
  }
  // "No harm on average" as a paired one-sided t-test over the seeds: the
  // mean change from the scale stage to the re-synced one must not be
  // significantly above zero (t at 95 % for n - 1 degrees of freedom). At a
  // few hundredths of a percent the TSSMs' edge noise is all that is left,
  // and a bare mean of five would be a coin's toss.
  constexpr double kT95FourDof = 2.132;
  static_assert(std::size(kSeeds) == 5, "kT95FourDof is for five seeds");
  for (const auto& [name, shape] : shapes) {
    const size_t n = scale[name].size();
    double mean = 0, var = 0;
    for (size_t i = 0; i < n; ++i) mean += (resynced[name][i] - scale[name][i]) / n;
    for (size_t i = 0; i < n; ++i)
      var += std::pow(resynced[name][i] - scale[name][i] - mean, 2) / (n - 1);
    EXPECT_LE(mean, kT95FourDof * std::sqrt(var / n))
        << name << ": e_tri_pct after re-sync minus after scale, mean " << mean << " (sd "
        << std::sqrt(var) << " over " << n << " seeds)";
  }
}

// The first frame after the true crossing of the first pass's edge `which`
// ("p_first" or "p_last" of truth.json's span).
int FrameAfterSpanEdge(const Survey& survey, const char* which) {
  const json truth = ReadJsonFile(survey.run / "truth" / "truth.json");
  const int p = truth["span"][which].get<int>();
  const core::CsvTable tssm =
      core::CsvTable::Read(survey.run / "truth" / "tssm.csv", {"p", "t_s"}).value();
  double t = 0;
  for (size_t r = 0; r < tssm.rows(); ++r) {
    if (tssm.Integer(r, "p").value() == p) t = tssm.Double(r, "t_s").value();
  }
  for (size_t f = 0; f < survey.vo.frames.size(); ++f) {
    if (survey.vo.frames[f].t_s > t) return static_cast<int>(f);
  }
  return -1;
}

bool HasWarning(const json& fusion, const std::string& text) {
  for (const json& w : fusion["warnings"]) {
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ImportFusion, TheReportsSayWhatTheImportLacked) {
  const Survey survey(kSeeds[0]);
  const Outcome keyframes = survey.Fuse("keyframes", {true, 5, 0, -1, -1});
  const json& in = keyframes.fusion["vo"]["import"];
  EXPECT_LT(in["frames_with_observations"].get<int>(), in["frames_posed"].get<int>());
  EXPECT_TRUE(keyframes.fusion["vo"]["keyframes"].is_null()) << "an import does not say";
  EXPECT_TRUE(HasWarning(keyframes.fusion, "held by their imported relative poses"));
  EXPECT_EQ(keyframes.metrics["vo_import"], in);
  EXPECT_TRUE(keyframes.fusion["stages"]["optimize"]["stepped"].get<bool>());

  const Outcome trajectory = survey.Fuse("trajectory", {false, 1, 0, -1, -1});
  EXPECT_EQ(trajectory.fusion["vo"]["import"]["map_points"], 0);
  EXPECT_TRUE(HasWarning(trajectory.fusion, "no map (trajectory only)"));
  EXPECT_GT(trajectory.fusion["stages"]["image_edges"]["deck_points_triangulated"].get<int>(), 50);
  EXPECT_EQ(trajectory.metrics["status"], "ok") << trajectory.metrics.dump();
}

TEST(ImportFusion, ALateStartIsNamedAsTheReason) {
  const Survey survey(kSeeds[1]);
  const int start = FrameAfterSpanEdge(survey, "p_first");
  ASSERT_GT(start, 0);
  const Outcome o = survey.Fuse("late", {true, 1, start, -1, -1});
  EXPECT_EQ(o.metrics["status"], "failed");
  const std::string reason = o.metrics["reason"].get<std::string>();
  EXPECT_NE(reason.find("no camera pose at the first pass's first plate edge"), std::string::npos)
      << reason;
  EXPECT_NE(reason.find("the trajectory starts at frame " + std::to_string(start)),
            std::string::npos)
      << reason;
  EXPECT_EQ(o.fusion["vo"]["import"]["first_posed_frame"], start);
}

TEST(ImportFusion, AGapOverAPlateEdgeIsNamed) {
  const Survey survey(kSeeds[2]);
  const int after = FrameAfterSpanEdge(survey, "p_last");
  ASSERT_GT(after, 3);
  const Outcome o = survey.Fuse("gap", {true, 1, 0, after - 3, after + 3});
  // The lost frames are a lost span, and the edge in the gap is named: as
  // the reason of a failed trial, or as a warning on a TSSM interpolated across it.
  bool spanned = false;
  for (const json& span : o.fusion["vo"]["lost_spans"])
    spanned = spanned || (span[0] == after - 3 && span[1] == after + 2);
  EXPECT_TRUE(spanned) << o.fusion["vo"]["lost_spans"].dump();
  EXPECT_EQ(o.metrics["vo_lost_spans"], o.fusion["vo"]["lost_spans"]);
  const std::string gap =
      "no pose from frame " + std::to_string(after - 3) + " to frame " + std::to_string(after + 2);
  if (o.metrics["status"] == "ok") {
    EXPECT_TRUE(HasWarning(o.fusion, gap)) << o.fusion["warnings"].dump();
  } else {
    EXPECT_NE(o.metrics["reason"].get<std::string>().find(gap), std::string::npos)
        << o.metrics["reason"];
  }
}

}  // namespace
}  // namespace trisense::testing
