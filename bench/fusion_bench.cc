// A whole trial on one core, as a study runs it (simulate, fuse, evaluate),
// against the survey it simulates; and each fusion stage on its own, on the
// paper_bridge dataset, from the state the stages before it left.
//
//   BM_Trial/<scenario>           wall time of simulate + fuse + evaluate;
//                                 realtime_x = survey duration / that time,
//                                 s_per_m = that time / metre of track
//   BM_FusionStage/<stage>        one stage (DESIGN.md section 4), timed alone
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "bench/bench_util.h"
#include "core/fusion/fusion_run.h"
#include "core/fusion/pipeline.h"
#include "core/fusion/stages.h"
#include "core/io/check.h"
#include "eval/fusion_keys/fusion_keys.h"
#include "eval/metrics/metrics.h"
#include "sim/dataset/simulate.h"
#include "sim/scenario/scenario.h"

namespace {

namespace fs = std::filesystem;
using namespace trisense;

using bench::Scratch;
using bench::Since;

sim::Scenario Shipped(const std::string& name) {
  return sim::LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/" + name + ".yaml", {})
      .value();
}

// One trial in `out` (replaced): simulate, fuse and evaluate on one core,
// the images held in memory (a study's trial without --keep-images).
struct TrialTimes {
  double simulate_s = 0, fuse_s = 0, evaluate_s = 0, survey_s = 0, track_m = 0;
  bool ok = false;
};
TrialTimes RunTrial(const sim::Scenario& scenario, const fs::path& out) {
  fs::remove_all(out);
  TrialTimes t;
  auto start = std::chrono::steady_clock::now();
  sim::SimulateOptions simulate;
  simulate.threads = 1;
  core::HeldImages held;
  simulate.hold_images = &held;
  const sim::SimulateSummary simulated = sim::Simulate(scenario, out, simulate).value();
  t.simulate_s = Since(start);
  t.survey_s = simulated.duration_s;
  t.track_m = simulated.path_length_m;
  start = std::chrono::steady_clock::now();
  cv::setNumThreads(1);
  const core::FusionOptions options = eval::FusionOptionsOf(scenario).value();
  const core::FusionSummary fused =
      core::Fuse(out / "dataset", out, options, {}, {}, &held).value();
  t.fuse_s = Since(start);
  start = std::chrono::steady_clock::now();
  const nlohmann::ordered_json metrics = eval::EvaluateRun(out).value();
  t.evaluate_s = Since(start);
  t.ok = fused.ok && metrics["status"] == "ok";
  return t;
}

void BM_Trial(benchmark::State& state, const std::string& name) {
  const sim::Scenario scenario = Shipped(name);
  TrialTimes t;
  for (auto _ : state) {
    t = RunTrial(scenario, Scratch() / ("trial_" + name));
    state.SetIterationTime(t.simulate_s + t.fuse_s + t.evaluate_s);
  }
  const double wall = t.simulate_s + t.fuse_s + t.evaluate_s;
  state.counters["survey_s"] = t.survey_s;
  state.counters["track_m"] = t.track_m;
  state.counters["simulate_s"] = t.simulate_s;
  state.counters["fuse_s"] = t.fuse_s;
  state.counters["evaluate_s"] = t.evaluate_s;
  state.counters["realtime_x"] = t.survey_s / wall;
  state.counters["s_per_m"] = wall / t.track_m;
  if (!t.ok) state.SkipWithError("the trial's fusion or evaluation failed");
}

// The run as each stage finds it, from one fusion of paper_bridge's dataset.
class StageInputs {
 public:
  static const StageInputs& Get() {
    static const StageInputs inputs;
    return inputs;
  }
  const core::FusionRun& Before(const std::string& stage) const { return *before_.at(stage); }
  const fs::path& fused() const { return fused_; }

 private:
  StageInputs() : fused_(Scratch() / "stage_fused") {
    const sim::Scenario scenario = Shipped("paper_bridge");
    const fs::path run = Scratch() / "stage_run";
    sim::SimulateOptions simulate;  // all cores: the dataset does not depend on it
    sim::Simulate(scenario, run, simulate).value();
    options_ = eval::FusionOptionsOf(scenario).value();
    cv::setNumThreads(1);
    fs::create_directories(fused_);
    const std::span<const core::FusionStage> stages = core::FusionStages();
    auto first = std::make_unique<core::FusionRun>(run / "dataset", options_, progress_, fused_);
    const core::Status read = core::ReadInputs(*first);
    TS_CHECK(read.ok()) << read.message();
    before_.emplace(stages.front().name, std::move(first));
    size_t next = 1;
    // The copies keep references to the options and the progress function:
    // both are members, which outlive them.
    core::Fuse(run / "dataset", run, options_, progress_, [&](const char*, core::FusionRun& r) {
      if (next < stages.size()) {
        auto copy = std::make_unique<core::FusionRun>(r);
        copy->fused = fused_;
        before_.emplace(stages[next++].name, std::move(copy));
      }
      return true;
    }).value();
  }
  fs::path fused_;
  core::FusionOptions options_;
  core::StageProgressFn progress_;
  std::map<std::string, std::unique_ptr<core::FusionRun>> before_;
};

void BM_FusionStage(benchmark::State& state, const core::FusionStage& stage) {
  const StageInputs& inputs = StageInputs::Get();
  for (auto _ : state) {
    core::FusionRun run = inputs.Before(stage.name);
    const auto start = std::chrono::steady_clock::now();
    const core::Expected<core::StageOutcome> outcome = stage.run(run);
    state.SetIterationTime(Since(start));
    if (!outcome.ok() || !outcome->goes_on()) {
      state.SkipWithError("the stage did not go on");
      break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* name : {"paper_bridge", "long_deck"}) {
    benchmark::RegisterBenchmark((std::string("BM_Trial/") + name).c_str(), BM_Trial,
                                 std::string(name))
        ->Unit(benchmark::kSecond)
        ->UseManualTime()
        ->Iterations(1);
  }
  for (const core::FusionStage& stage : core::FusionStages()) {
    benchmark::RegisterBenchmark((std::string("BM_FusionStage/") + stage.name).c_str(),
                                 BM_FusionStage, stage)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(3);  // copying the run costs more than the shortest stages
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
