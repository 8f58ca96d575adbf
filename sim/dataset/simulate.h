#pragma once
// Simulates one survey: renders the camera frames and writes the dataset a
// field crew would bring home (dataset/) and what only a simulator knows
// (truth/), as DESIGN.md section 3 lays out. Both folders are built under a
// staging name and renamed when complete.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/io/held_images.h"
#include "core/io/status.h"
#include "sim/camera/renderer.h"
#include "sim/scenario/scenario.h"
#include "sim/trajectory/cart_motion.h"

namespace trisense::sim {

// Called as work advances: stage name, units done, units in the stage.
using ProgressFn = std::function<void(const std::string& stage, size_t done, size_t total)>;

struct SimulateOptions {
  int threads = 0;      // worker threads; 0: all cores. Results do not depend on it.
  ProgressFn progress;  // optional
  // Where the camera images go instead of their PNG files (optional):
  // frames.csv names them as ever, the folder camera/images is not made, and
  // truth.json's dataset hash counts them held (core/io/content_hash.h).
  core::HeldImages* hold_images = nullptr;
};

// Summary of what was written.
struct SimulateSummary {
  size_t frames = 0;
  size_t scans = 0;
  double duration_s = 0.0;
  double path_length_m = 0.0;
};

core::Expected<SimulateSummary> Simulate(const Scenario& scenario,
                                         const std::filesystem::path& out_dir,
                                         const SimulateOptions& options);

// The camera model the simulator renders with (also written to calib.yaml).
core::CameraModel ScenarioCamera(const Scenario& scenario);
// The camera as calibration gives it (calib.yaml): the rendering camera with
// fx, fy, cx, cy each off by N(0, camera.calib_error_px) and k1 by
// N(0, camera.calib_error_k1), drawn once per seed.
core::CameraModel CalibratedCamera(const Scenario& scenario);
// The camera's poses over an exposure centred on t_s: one per sample of a
// pixel (camera.supersampling squared), evenly spaced over camera.exposure_s;
// the one pose at t_s without exposure time.
std::vector<core::Rigid3d> ExposurePoses(const Scenario& s, const CartMotion& motion, double t_s);

// Frame k's gain: 1 + N(0, camera.gain_jitter), at least 0.1.
double FrameGain(const Scenario& scenario, size_t k);

// Frame k of the survey as its camera takes it, exposed around t_s: its
// exposure's poses, its gain and its own sensor noise (what Simulate writes).
core::ImageRgb8 RenderSurveyFrame(const Scenario& scenario, const CameraRenderer& renderer,
                                  const CartMotion& motion, size_t k, double t_s, int threads);
// A frame's file as the camera records it: PNG, or JPEG at camera.jpeg_quality.
std::vector<std::uint8_t> EncodeFrame(const Scenario& scenario, const core::ImageRgb8& image);
// The pixels that file holds (the image itself for PNG, its decoded JPEG).
core::ImageRgb8 AsRecorded(const Scenario& scenario, core::ImageRgb8 image);

}  // namespace trisense::sim
