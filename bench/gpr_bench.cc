// GPR simulation cost: the B-scan of paper_bridge's deck (rebar mats, slab,
// two plates) on one core, at 1024 samples and at 512 for comparison.
#include <benchmark/benchmark.h>

#include "sim/gpr/gpr_model.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace {

using trisense::sim::AntennaPose;
using trisense::sim::GprModel;
using trisense::sim::Scenario;
using trisense::sim::World;

std::vector<AntennaPose> Line(int scans, double spm) {
  std::vector<AntennaPose> poses;
  for (int j = 0; j < scans; ++j) poses.push_back({Eigen::Vector2d(0.8 + j / spm, 0.02), 0.0});
  return poses;
}

void BM_SimulateBscan(benchmark::State& state) {
  const Scenario s =
      trisense::sim::LoadScenario("", {{"gpr.samples", std::to_string(state.range(0))}}).value();
  const World world(s);
  const GprModel model(s.gpr, world);
  const std::vector<AntennaPose> poses = Line(2000, s.gpr.scans_per_m);
  for (auto _ : state) benchmark::DoNotOptimize(model.BScan(poses, 1, 1).data());
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(poses.size()),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_SimulateBscan)->Arg(1024)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
