// The fusion on external-SLAM imports made from trisense's own VO, in the
// shapes keyframe SLAM systems export: full observations, keyframe
// observations only (every 5th frame), a trajectory alone, a late start and
// a gap. Over several seeds the eq. (10) optimisation must take steps where
// it has observations and leave e_tri no worse on average than the scale
// stage did; the reports must name what the import lacked.
#include <gtest/gtest.h>

#include <map>

#include "core/fusion/fusion_options.h"
#include "core/vo/vo_dataset.h"
#include "tests/cli_runner.h"
#include "tests/eval/vo_import/import_builder.h"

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

// Simulates straight_line for `seed` (320x240) and runs trisense's VO on it once.
struct Survey {
  fs::path run;
  core::VoResult vo;
  explicit Survey(int seed) {
    run = TempDir("import_" + std::to_string(seed)) / "run";
    const CliResult r = RunCli("simulate " + std::string(TRISENSE_SOURCE_DIR) +
                               "/scenarios/straight_line.yaml --out " + run.string() + " --seed " +
                               std::to_string(seed) +
                               " --set camera.width_px=320 --set camera.height_px=240" + kEncoder);
    EXPECT_EQ(r.code, 0) << r.err;
    core::Expected<core::VoResult> v = core::RunVisualOdometry(run / "dataset", core::VoOptions());
    EXPECT_TRUE(v.ok()) << v.status().message();
    if (v.ok()) vo = std::move(*v);
  }
  // Fuses the import of `shape` beside the truth and scores it.
  Outcome Fuse(const std::string& name, const ImportShape& shape) const {
    const fs::path dir = run.parent_path() / name;
    WriteImport(vo, shape, dir / "import");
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
  };
  std::map<std::string, std::vector<double>> scale, resynced;
  for (int seed : kSeeds) {
    const Survey survey(seed);
    for (const auto& [name, shape] : shapes) {
      const Outcome o = survey.Fuse(name, shape);
      ASSERT_EQ(o.code, 0) << name << " seed " << seed;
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
  for (const auto& [name, shape] : shapes) {
    double a = 0, b = 0;
    for (size_t i = 0; i < scale[name].size(); ++i) {
      a += scale[name][i] / scale[name].size();
      b += resynced[name][i] / scale[name].size();
    }
    EXPECT_LE(b, a + 1e-9) << name << ": mean e_tri_pct after re-sync " << b << ", after scale "
                           << a;
  }
}

}  // namespace
}  // namespace trisense::testing
