// Visual odometry cost on one core, on the same rendered 640x480 frames of
// straight_line: ORB extraction alone (the floor of any ORB pipeline)
// against the whole per-frame cost of the VO (extraction, tracking, and the
// keyframe mapping it triggers, amortised).
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/vo/visual_odometry.h"
#include "sim/camera/renderer.h"
#include "sim/dataset/simulate.h"
#include "sim/trajectory/cart_motion.h"

namespace {

using namespace trisense;

struct Frames {
  core::CameraModel camera;
  std::vector<cv::Mat> gray;
  double fps = 0.0;
};

// The first frames of straight_line at the given resolution, rendered once.
const Frames& Rendered(int width, int height) {
  static std::map<std::pair<int, int>, Frames> cache;
  auto [it, fresh] = cache.try_emplace({width, height});
  if (!fresh) return it->second;
  const sim::Scenario s =
      sim::LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml",
                        {{"camera.width_px", std::to_string(width)},
                         {"camera.height_px", std::to_string(height)}})
          .value();
  const sim::World world(s);
  const sim::CartMotion motion(s);
  Frames& f = it->second;
  f.camera = sim::ScenarioCamera(s);
  f.fps = s.camera.fps;
  const sim::CameraRenderer renderer(world, f.camera, s.camera.supersampling);
  for (int k = 0; k < 40; ++k) {
    const core::ImageRgb8 rgb =
        renderer.Render(motion.DeckFromCamera(k / s.camera.fps), s.camera.noise_sigma, k, 0);
    cv::Mat gray;
    cv::cvtColor(
        cv::Mat(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data())), gray,
        cv::COLOR_RGB2GRAY);
    f.gray.push_back(gray);
  }
  return f;
}

void BM_OrbExtract(benchmark::State& state) {
  cv::setNumThreads(1);
  const Frames& f = Rendered(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const core::ExtractorOptions options;
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        core::ExtractFeatures(f.gray[k++ % f.gray.size()], f.camera, options).size());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

// The whole VO (extraction, tracking, keyframes, local mapping and bundle
// adjustment) over the same frames as BM_OrbExtract, a fresh VO per pass;
// the time shown is per frame (the pass's wall time over its frames), so it
// reads against BM_OrbExtract's directly.
void BM_VoSequence(benchmark::State& state) {
  cv::setNumThreads(1);
  const Frames& f = Rendered(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    core::VisualOdometry vo(f.camera, core::VoOptions());
    for (size_t k = 0; k < f.gray.size(); ++k)
      vo.AddFrame(static_cast<int>(k), k / f.fps, f.gray[k]);
    benchmark::DoNotOptimize(vo.map().keyframes().size());
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
        static_cast<double>(f.gray.size()));
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["camera_rate_x"] =
      benchmark::Counter(1.0 / f.fps, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_OrbExtract)->Args({640, 480})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VoSequence)
    ->Args({640, 480})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
