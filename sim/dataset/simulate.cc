#include "sim/dataset/simulate.h"

#include <omp.h>

#include <atomic>
#include <cstdio>

#include "core/io/camera_dataset.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/image.h"
#include "core/io/tum.h"
#include "sim/camera/renderer.h"
#include "sim/random/rng.h"
#include "sim/trajectory/cart_motion.h"
#include "sim/world/world.h"

namespace trisense::sim {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;

namespace {

struct FrameTiming {
  double stamp_s;     // what the camera clock says
  double exposure_s;  // when the image was really taken
};

// Frame times of the camera clock over the survey, with dropped frames and
// timestamp jitter as the scenario asks.
std::vector<FrameTiming> CameraTimes(const Scenario& s, double duration_s) {
  Rng rng(s.seed, 0, Stream::kFrameTiming);
  std::vector<FrameTiming> out;
  const double period = 1.0 / s.camera.fps;
  for (int k = 0;; ++k) {
    const double t = k * period;
    if (t > duration_s) break;
    const double drop = rng.Uniform();
    const double jitter = rng.Normal(0.0, s.camera.timestamp_jitter_s);
    if (drop < s.camera.dropped_frame_rate) continue;
    // The stamp is the nominal time plus jitter; the exposure is at the nominal time.
    const double stamp = std::max(0.0, t + jitter);
    if (!out.empty() && stamp <= out.back().stamp_s) continue;
    out.push_back({stamp, t});
  }
  return out;
}

std::string FormatLandmarks(const World& world) {
  std::string out = "# top-face corners of each plate, deck frame, in order around the plate\nplates:\n";
  for (const Plate& p : world.plates()) {
    out += "  - id: " + std::to_string(p.id) + "\n    corners:\n";
    for (const Eigen::Vector3d& c : p.TopCorners()) {
      out += "      - [" + core::FormatDouble(c.x()) + ", " + core::FormatDouble(c.y()) + ", " +
             core::FormatDouble(c.z()) + "]\n";
    }
  }
  return out;
}

}  // namespace

core::CameraModel ScenarioCamera(const Scenario& s) {
  core::CameraModel c = core::CameraModel::FromHfov(s.camera.width_px, s.camera.height_px, s.camera.hfov_deg);
  c.k1 = s.camera.k1;
  c.k2 = s.camera.k2;
  c.p1 = s.camera.p1;
  c.p2 = s.camera.p2;
  c.fps = s.camera.fps;
  return c;
}

Expected<SimulateSummary> Simulate(const Scenario& scenario, const fs::path& out_dir, const SimulateOptions& options) {
  const World world(scenario);
  const CartMotion motion(scenario);
  const core::CameraModel camera = ScenarioCamera(scenario);

  Expected<core::StagedDir> dataset = core::StagedDir::Create(out_dir / "dataset");
  if (!dataset.ok()) return dataset.status();
  Expected<core::StagedDir> truth = core::StagedDir::Create(out_dir / "truth");
  if (!truth.ok()) return truth.status();
  const fs::path cam_dir = dataset->path() / "camera";
  fs::create_directories(cam_dir / "images");

  // Camera: frames rendered in parallel, one thread per frame.
  const std::vector<FrameTiming> times = CameraTimes(scenario, motion.duration_s());
  const CameraRenderer renderer(world, camera, scenario.camera.supersampling);
  std::vector<core::FrameRecord> frames(times.size());
  std::vector<core::StampedPose> poses(times.size());
  std::vector<std::string> errors(times.size());
  std::atomic<size_t> done{0};
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (size_t k = 0; k < times.size(); ++k) {
    const core::Rigid3d deck_from_cam = motion.DeckFromCamera(times[k].exposure_s);
    const std::uint64_t noise_key = HashKey(scenario.seed, k, static_cast<std::uint64_t>(Stream::kCameraNoise));
    const core::ImageRgb8 image = renderer.Render(deck_from_cam, scenario.camera.noise_sigma, noise_key, 1);
    char name[32];
    std::snprintf(name, sizeof(name), "images/%06zu.png", k);
    const Status written = core::WritePng(cam_dir / name, image);
    if (!written.ok()) errors[k] = written.message();
    frames[k] = {static_cast<int>(k), times[k].stamp_s, name};
    poses[k] = {times[k].stamp_s, deck_from_cam};
    const size_t n = ++done;
    if (options.progress) {
#pragma omp critical(trisense_progress)
      options.progress("render", n, times.size());
    }
  }
  for (const std::string& e : errors) {
    if (!e.empty()) return Status::Error(e);
  }
  TS_RETURN_IF_ERROR(core::WriteTextFile(cam_dir / "calib.yaml", core::FormatCalib(camera)));
  TS_RETURN_IF_ERROR(core::WriteTextFile(cam_dir / "frames.csv", core::FormatFrames(frames)));
  TS_RETURN_IF_ERROR(core::WriteTum(truth->path() / "camera_poses.tum", poses));
  TS_RETURN_IF_ERROR(core::WriteTextFile(truth->path() / "landmarks.yaml", FormatLandmarks(world)));

  TS_RETURN_IF_ERROR(dataset->Commit());
  TS_RETURN_IF_ERROR(truth->Commit());
  SimulateSummary summary;
  summary.frames = frames.size();
  summary.duration_s = motion.duration_s();
  summary.path_length_m = motion.path().length_m();
  return summary;
}

}  // namespace trisense::sim
