// The deck plans of one fused survey (`trisense map`), and their scoring
// against the truth, on one core:
//
//   BM_Plans/<scenario>   wall time of core::MakePlans (orthomosaic, GPR
//                         migration and slice, picks, GeoTIFFs and PNGs);
//                         surface_mpx = the mosaic's megapixels, s_per_m2 =
//                         that time per square metre of the plan's extent
//   BM_ScorePlans/<scenario>  eval::ScorePlans: the true orthophoto, the
//                         tile-by-tile phase correlation, the picks' errors
// The survey is simulated and fused once per scenario, outside the timing.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "bench/bench_util.h"
#include "core/fusion/pipeline.h"
#include "core/io/check.h"
#include "core/io/file_util.h"
#include "core/plans/plans.h"
#include "eval/fusion_keys/fusion_keys.h"
#include "eval/plan_scores/plan_scores.h"
#include "sim/dataset/simulate.h"
#include "sim/scenario/scenario.h"

namespace {

namespace fs = std::filesystem;
using namespace trisense;

using bench::Scratch;
using bench::Since;

// A fused run of the shipped scenario, its images held in memory.
struct FusedRun {
  fs::path dir;
  core::HeldImages held;
};
FusedRun& Fused(const std::string& name) {
  static std::map<std::string, FusedRun> runs;
  auto [it, fresh] = runs.try_emplace(name);
  if (!fresh) return it->second;
  FusedRun& run = it->second;
  run.dir = Scratch() / name;
  const sim::Scenario scenario =
      sim::LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/" + name + ".yaml", {})
          .value();
  sim::SimulateOptions simulate;
  simulate.hold_images = &run.held;
  sim::Simulate(scenario, run.dir, simulate).value();
  // What the scoring renders the true orthophoto from, as `run` leaves it.
  TS_CHECK(
      core::WriteTextFile(run.dir / "scenario.resolved.yaml", sim::FormatScenario(scenario)).ok());
  const core::FusionOptions options = eval::FusionOptionsOf(scenario).value();
  const core::FusionSummary fused =
      core::Fuse(run.dir / "dataset", run.dir, options, {}, {}, &run.held).value();
  TS_CHECK(fused.ok) << name << ": the fusion failed";
  return run;
}

void BM_Plans(benchmark::State& state, const std::string& name) {
  FusedRun& run = Fused(name);
  cv::setNumThreads(1);
  core::PlansSummary summary;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const core::Expected<core::PlansSummary> plans =
        core::MakePlans(run.dir / "dataset", run.dir / "fused", run.dir / "map", {}, &run.held);
    state.SetIterationTime(Since(start));
    if (!plans.ok()) {
      state.SkipWithError(plans.status().message().c_str());
      return;
    }
    summary = *plans;
  }
  const double area_m2 = summary.width * summary.px_m * summary.height * summary.px_m;
  state.counters["surface_mpx"] = 1e-6 * summary.width * summary.height;
  state.counters["frames"] = summary.frames;
  state.counters["picks"] = summary.picks;
  state.counters["plan_m2"] = area_m2;
  state.counters["s_per_m2"] = benchmark::Counter(
      area_m2, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_ScorePlans(benchmark::State& state, const std::string& name) {
  FusedRun& run = Fused(name);
  if (!fs::exists(run.dir / "map" / "map.json")) {
    const bool made =
        core::MakePlans(run.dir / "dataset", run.dir / "fused", run.dir / "map", {}, &run.held)
            .ok();
    TS_CHECK(made) << name << ": no plans";
  }
  cv::setNumThreads(1);
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const core::Expected<nlohmann::ordered_json> scores = eval::ScorePlans(run.dir);
    state.SetIterationTime(Since(start));
    if (!scores.ok()) {
      state.SkipWithError(scores.status().message().c_str());
      return;
    }
    state.counters["tiles"] = (*scores)["map_mosaic_tiles"].get<double>();
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"paper_bridge", "long_deck"}) {
    benchmark::RegisterBenchmark((std::string("BM_Plans/") + name).c_str(), BM_Plans,
                                 std::string(name))
        ->Unit(benchmark::kSecond)
        ->UseManualTime()
        ->Iterations(1);
    benchmark::RegisterBenchmark((std::string("BM_ScorePlans/") + name).c_str(), BM_ScorePlans,
                                 std::string(name))
        ->Unit(benchmark::kSecond)
        ->UseManualTime()
        ->Iterations(1);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
