// Camera simulation cost on one core: the bare Embree intersection of the
// renderer's primary rays (the floor) against the full render of the same
// rays (shading, averaging, noise). Same scene, same resolution, same pose;
// the field-like paper_bridge and, for comparison, its idealised world.
#include <benchmark/benchmark.h>

#include "sim/camera/renderer.h"
#include "sim/dataset/simulate.h"
#include "sim/scenario/scenario.h"
#include "sim/trajectory/cart_motion.h"

namespace {

using trisense::sim::CameraRenderer;
using trisense::sim::CartMotion;
using trisense::sim::Scenario;
using trisense::sim::World;

struct Fixture {
  Scenario scenario;
  World world;
  CartMotion motion;
  CameraRenderer renderer;
  trisense::core::Rigid3d pose;

  // `file`: a scenario file; empty: the built-in paper_bridge (field-like).
  static Scenario Load(const std::string& file, int w, int h) {
    Scenario s = trisense::sim::LoadScenario(file, {{"camera.width_px", std::to_string(w)},
                                                    {"camera.height_px", std::to_string(h)}})
                     .value();
    return s;
  }
  Fixture(int w, int h, const std::string& file = "")
      : scenario(Load(file, w, h)),
        world(scenario),
        motion(scenario),
        renderer(world, trisense::sim::ScenarioCamera(scenario), scenario.camera.supersampling),
        // A frame over the first plate: deck, plate top and sides in view.
        pose(motion.DeckFromCamera(motion.TimeAtPathLength(1.2))) {}
};

void BM_EmbreePrimaryRays(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.TraceOnly(f.pose, 1));
  const double rays = static_cast<double>(state.range(0) * state.range(1)) *
                      f.scenario.camera.supersampling * f.scenario.camera.supersampling;
  state.counters["rays_per_s"] =
      benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_RenderFrame(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    trisense::core::ImageRgb8 image =
        f.renderer.Render(f.pose, f.scenario.camera.noise_sigma, 7, 1);
    benchmark::DoNotOptimize(image.data.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

// The same frame as the survey takes it: exposed while the cart moves
// (camera.exposure_s; each pixel's samples spread over the exposure's poses,
// ExposurePoses), what a trial pays per frame.
void BM_RenderFrameExposed(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const std::vector<trisense::core::Rigid3d> exposure =
      trisense::sim::ExposurePoses(f.scenario, f.motion, f.motion.TimeAtPathLength(1.2));
  for (auto _ : state) {
    trisense::core::ImageRgb8 image =
        f.renderer.Render(exposure, f.scenario.camera.noise_sigma, 7, 1);
    benchmark::DoNotOptimize(image.data.data());
  }
  state.counters["poses"] = static_cast<double>(exposure.size());
}

// The same survey in the idealised world (scenarios/ideal.yaml: no shadow,
// glare, wear, wet spots or vignetting): the shading the nuisances add.
void BM_RenderFrameIdeal(benchmark::State& state) {
  Fixture f(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
            std::string(TRISENSE_SOURCE_DIR) + "/scenarios/ideal.yaml");
  for (auto _ : state) {
    trisense::core::ImageRgb8 image =
        f.renderer.Render(f.pose, f.scenario.camera.noise_sigma, 7, 1);
    benchmark::DoNotOptimize(image.data.data());
  }
}

BENCHMARK(BM_EmbreePrimaryRays)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderFrame)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderFrameExposed)->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderFrameIdeal)->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
