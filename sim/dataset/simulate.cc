#include "sim/dataset/simulate.h"

#include <omp.h>

#include <atomic>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/io/camera_dataset.h"
#include "core/io/content_hash.h"
#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/file_util.h"
#include "core/io/image.h"
#include "core/io/rig.h"
#include "core/io/tum.h"
#include "sim/camera/renderer.h"
#include "sim/dataset/tssm_truth.h"
#include "sim/encoder/encoder_model.h"
#include "sim/gpr/gpr_model.h"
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
  std::string out =
      "# top-face corners of each plate, deck frame, in order around the plate\nplates:\n";
  for (const Plate& p : world.plates()) {
    out += "  - id: " + std::to_string(p.id) + "\n    corners:\n";
    for (const Eigen::Vector3d& c : p.TopCorners()) {
      out += "      - [" + core::FormatDouble(c.x()) + ", " + core::FormatDouble(c.y()) + ", " +
             core::FormatDouble(c.z()) + "]\n";
    }
  }
  return out;
}

// The GPR side of the survey: scan trigger positions, the B-scan, the DZT.
struct GprSurvey {
  std::vector<double> s_m;  // true path length of each scan
  std::vector<AntennaPose> poses;
  core::DztFile dzt;
};

GprSurvey SimulateGpr(const Scenario& s, const World& world, const CartMotion& motion,
                      const EncoderModel& encoder, int threads) {
  GprSurvey g;
  const double length = motion.path().length_m();
  for (std::int64_t j = 0;; ++j) {
    const double sj = encoder.PathLengthOfScan(j, s.gpr.scans_per_m);
    if (sj > length) break;
    const core::Rigid3d deck_from_gpr = motion.DeckFromGpr(motion.TimeAtPathLength(sj));
    const Eigen::Vector3d forward = deck_from_gpr.rotation * Eigen::Vector3d::UnitX();
    g.s_m.push_back(sj);
    g.poses.push_back({deck_from_gpr.translation.head<2>(), std::atan2(forward.y(), forward.x())});
  }
  const GprModel model(s.gpr, world);
  core::Radargram r;
  r.samples = s.gpr.samples;
  r.scans = static_cast<int>(g.poses.size());
  r.data = model.BScan(g.poses, s.seed, threads);
  core::DztHeader h;
  h.rh_nsamp = s.gpr.samples;
  h.rh_bits = s.gpr.bits;
  h.rh_zero = s.gpr.bits == 8 ? 0x80 : s.gpr.bits == 16 ? 0x8000 : 0;
  h.rhf_spm = static_cast<float>(s.gpr.scans_per_m);
  h.rhf_mpm = 1.0f;
  h.rhf_range = static_cast<float>(s.gpr.range_ns);
  h.rhf_epsr = static_cast<float>(s.deck.eps_r);
  h.rhf_depth =
      static_cast<float>(s.gpr.range_ns * kSpeedOfLightMPerNs / (2.0 * std::sqrt(s.deck.eps_r)));
  h.rh_antname =
      std::to_string(static_cast<int>(std::lround(s.gpr.center_freq_ghz * 1000))) + "MHz";
  h.rh_name = "TRISENSE";
  g.dzt.headers = {h};
  g.dzt.channels = {std::move(r)};
  // A user mark every metre of encoder distance.
  const int per_mark = static_cast<int>(std::lround(s.gpr.scans_per_m));
  for (int j = 0; j < g.dzt.scans(); j += per_mark) g.dzt.marks.push_back(j);
  return g;
}

// T_cam_from_gpr as calibration gives it: the true one perturbed by
// rig.calib_error_m per axis and rig.calib_error_deg about each axis.
core::Rig CalibratedRig(const Scenario& s, const CartMotion& motion, const World& world) {
  Rng rng(s.seed, 0, Stream::kCalibration);
  const core::Rigid3d truth = motion.gpr_from_camera().Inverse();
  const Eigen::Vector3d dt(rng.Normal(0.0, s.rig.calib_error_m),
                           rng.Normal(0.0, s.rig.calib_error_m),
                           rng.Normal(0.0, s.rig.calib_error_m));
  const double sd = s.rig.calib_error_deg * M_PI / 180.0;
  const Eigen::Vector3d dr(rng.Normal(0.0, sd), rng.Normal(0.0, sd), rng.Normal(0.0, sd));
  const Eigen::Quaterniond error =
      dr.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(dr.norm(), dr.normalized()))
                    : Eigen::Quaterniond::Identity();
  core::Rig rig;
  rig.cam_from_gpr = core::Rigid3d(error * truth.rotation, truth.translation + dt);
  rig.landmarks = world.catalogue();
  rig.cam_from_gpr_sigma_m = s.rig.calib_error_m;
  rig.cam_from_gpr_sigma_rad = sd;
  rig.encoder_scale_sigma = s.encoder.scale_sigma;
  rig.encoder_walk_sigma_m_per_sqrt_m = EncoderModel::WalkSigma(s.encoder);
  rig.encoder_turn_walk_sigma_m_per_sqrt_m = EncoderModel::TurnWalkSigma(s.encoder);
  rig.gpr_antenna = core::GprAntenna{s.gpr.antenna_height_m, s.gpr.tx_rx_offset_m, 0.0};
  return rig;
}

std::string FormatGprScans(const GprSurvey& g, const Scenario& s, const World& world) {
  core::CsvWriter csv({"j", "l_m", "s_m", "x_m", "y_m", "z_m"});
  for (size_t j = 0; j < g.poses.size(); ++j) {
    const Eigen::Vector2d& xy = g.poses[j].xy_m;
    csv.Add(j).Add(static_cast<double>(j) / s.gpr.scans_per_m).Add(g.s_m[j]);
    csv.Add(xy.x()).Add(xy.y()).Add(world.surface().Height(xy.x(), xy.y()));
    csv.EndRow();
  }
  return csv.text();
}

std::string FormatTssm(const std::vector<TrueCrossing>& crossings) {
  core::CsvWriter csv({"p", "edge", "t_s", "x_m", "y_m", "z_m", "s_m", "l_m", "traversal_m"});
  for (const TrueCrossing& c : crossings) {
    csv.Add(c.p)
        .Add(EdgeId(c))
        .Add(c.t_s)
        .Add(c.xyz_m.x())
        .Add(c.xyz_m.y())
        .Add(c.xyz_m.z())
        .Add(c.s_m)
        .Add(c.l_m)
        .Add(c.traversal_m);
    csv.EndRow();
  }
  return csv.text();
}

// truth.json: the span of the paper's Table I (first to last crossing of the
// first pass) and what the wheel alone makes of it.
nlohmann::ordered_json TruthSummary(const Scenario& s, const CartMotion& motion,
                                    const EncoderModel& encoder,
                                    const std::vector<TrueCrossing>& crossings, size_t frames,
                                    size_t scans) {
  nlohmann::ordered_json j;
  if (const std::optional<CrossingSpan> span = FirstPassSpan(crossings)) {
    const TrueCrossing* first = span->first;
    const TrueCrossing* last = span->last;
    const double d_gt = (last->xyz_m - first->xyz_m).norm();
    const double l_span = last->l_m - first->l_m;
    const double e_wheel = std::abs(l_span - d_gt);
    j["span"] = {{"p_first", first->p}, {"p_last", last->p}};
    j["d_gt_m"] = d_gt;
    j["d_gt_path_m"] = last->s_m - first->s_m;
    j["l_span_m"] = l_span;
    j["e_wheel_m"] = e_wheel;
    j["e_wheel_pct"] = 100.0 * e_wheel / d_gt;
    j["e_max_m"] = 0.02 * l_span;
    j["e_max_pct"] = 100.0 * 0.02 * l_span / d_gt;
  } else {
    j["span"] = nullptr;
  }
  j["crossings"] = crossings.size();
  j["total_travel_m"] = motion.path().length_m();
  j["encoder_travel_m"] = encoder.Reading(motion.path().length_m());
  j["duration_s"] = motion.duration_s();
  j["frames"] = frames;
  j["scans"] = scans;
  j["encoder_scale_error"] = s.encoder.scale_error;
  // The deck's shape (z above the nominal plane z = 0, sim/surface/deck_surface.h).
  {
    const DeckSurface& surface = motion.surface();
    nlohmann::ordered_json joints = nlohmann::ordered_json::array();
    for (size_t i = 0; i < surface.joint_x().size(); ++i)
      joints.push_back({{"x_m", surface.joint_x()[i]}, {"step_m", surface.joint_step()[i]}});
    j["deck_surface"] = {{"flat", surface.flat()},
                         {"length_m", s.deck.length_m},
                         {"cross_slope", s.deck.cross_slope},
                         {"crown_y_m", s.deck.crown_y_m},
                         {"grade", s.deck.grade},
                         {"vertical_curve_m", s.deck.vertical_curve_m},
                         {"joints", joints}};
  }
  j["slip_sum_m"] = encoder.SlipSum();
  nlohmann::ordered_json slips = nlohmann::ordered_json::array();
  for (const SlipEvent& e : encoder.slips()) {
    slips.push_back({{"s_m", e.s_m},
                     {"length_m", e.length_m},
                     {"magnitude_m", e.magnitude_m},
                     {"in_turn", e.in_turn}});
  }
  j["slips"] = slips;
  const core::Rigid3d gpr_from_cam = motion.gpr_from_camera();
  j["T_cam_from_gpr_true"] = {
      {"translation_m",
       {gpr_from_cam.Inverse().translation.x(), gpr_from_cam.Inverse().translation.y(),
        gpr_from_cam.Inverse().translation.z()}},
      {"rotation_xyzw",
       {gpr_from_cam.Inverse().rotation.x(), gpr_from_cam.Inverse().rotation.y(),
        gpr_from_cam.Inverse().rotation.z(), gpr_from_cam.Inverse().rotation.w()}}};
  return j;
}

}  // namespace

core::CameraModel ScenarioCamera(const Scenario& s) {
  core::CameraModel c =
      core::CameraModel::FromHfov(s.camera.width_px, s.camera.height_px, s.camera.hfov_deg);
  c.k1 = s.camera.k1;
  c.k2 = s.camera.k2;
  c.p1 = s.camera.p1;
  c.p2 = s.camera.p2;
  c.fps = s.camera.fps;
  return c;
}

core::CameraModel CalibratedCamera(const Scenario& s) {
  core::CameraModel c = ScenarioCamera(s);
  Rng rng(s.seed, 1, Stream::kCalibration);
  c.fx += rng.Normal(0.0, s.camera.calib_error_px);
  c.fy += rng.Normal(0.0, s.camera.calib_error_px);
  c.cx += rng.Normal(0.0, s.camera.calib_error_px);
  c.cy += rng.Normal(0.0, s.camera.calib_error_px);
  c.k1 += rng.Normal(0.0, s.camera.calib_error_k1);
  // Drawn after the others, so that a scenario without them keeps its draws.
  c.k2 += rng.Normal(0.0, s.camera.calib_error_k2);
  c.p1 += rng.Normal(0.0, s.camera.calib_error_p1);
  c.p2 += rng.Normal(0.0, s.camera.calib_error_p2);
  c.rolling_shutter_s = s.camera.rolling_shutter_s;
  return c;
}

std::vector<core::Rigid3d> ExposurePoses(const Scenario& s, const CartMotion& motion, double t_s) {
  if (s.camera.exposure_s <= 0.0) return {motion.DeckFromCamera(t_s)};
  const int n = s.camera.supersampling * s.camera.supersampling;
  std::vector<core::Rigid3d> poses;
  for (int i = 0; i < n; ++i)
    poses.push_back(motion.DeckFromCamera(t_s + s.camera.exposure_s * ((i + 0.5) / n - 0.5)));
  return poses;
}

double FrameGain(const Scenario& s, size_t k) {
  if (s.camera.gain_jitter <= 0.0) return 1.0;
  Rng rng(s.seed, k, Stream::kCameraGain);
  return std::max(0.1, 1.0 + rng.Normal(0.0, s.camera.gain_jitter));
}

// A blinded frame (camera.blind_*) is over-exposed thirty times: white but
// for the plates' black.
constexpr double kBlindGain = 30.0;

bool Blinded(const Scenario& s, double t_s) {
  return s.camera.blind_duration_s > 0.0 && t_s >= s.camera.blind_start_s &&
         t_s < s.camera.blind_start_s + s.camera.blind_duration_s;
}

core::ImageRgb8 RenderSurveyFrame(const Scenario& s, const CameraRenderer& renderer,
                                  const CartMotion& motion, size_t k, double t_s, int threads) {
  const std::uint64_t noise_key =
      HashKey(s.seed, k, static_cast<std::uint64_t>(Stream::kCameraNoise));
  const double gain = FrameGain(s, k) * (Blinded(s, t_s) ? kBlindGain : 1.0);
  core::ImageRgb8 image;
  if (s.camera.rolling_shutter_s > 0.0) {
    // Row v is exposed (v + 0.5) / H - 0.5 of the readout after the frame's
    // moment (its middle row's).
    const double rows = s.camera.height_px;
    image = renderer.Render(
        [&](int v) {
          return ExposurePoses(s, motion,
                               t_s + s.camera.rolling_shutter_s * ((v + 0.5) / rows - 0.5));
        },
        s.camera.noise_sigma, noise_key, threads, gain);
  } else {
    image = renderer.Render(ExposurePoses(s, motion, t_s), s.camera.noise_sigma, noise_key, threads,
                            gain);
  }
  return image;
}

std::vector<std::uint8_t> EncodeFrame(const Scenario& s, const core::ImageRgb8& image) {
  return s.camera.jpeg_quality > 0 ? core::EncodeJpeg(image, s.camera.jpeg_quality)
                                   : core::EncodePng(image);
}

core::ImageRgb8 AsRecorded(const Scenario& s, core::ImageRgb8 image) {
  if (s.camera.jpeg_quality <= 0) return image;
  Expected<core::ImageRgb8> decoded = core::DecodeImage(EncodeFrame(s, image));
  TS_CHECK(decoded.ok()) << decoded.status().message();
  return std::move(*decoded);
}

namespace {

// The camera's frames and their true poses.
struct RenderedCamera {
  std::vector<core::FrameRecord> frames;
  std::vector<core::StampedPose> poses;
};

// Every frame rendered, in parallel (one thread per frame), and written to
// cam_dir/images (or held, SimulateOptions::hold_images).
Expected<RenderedCamera> RenderCamera(const Scenario& scenario, const World& world,
                                      const CartMotion& motion, const core::CameraModel& camera,
                                      const fs::path& cam_dir, const SimulateOptions& options,
                                      int threads) {
  const std::vector<FrameTiming> times = CameraTimes(scenario, motion.duration_s());
  const CameraRenderer renderer(world, camera, scenario.camera.supersampling,
                                scenario.camera.vignetting, scenario.camera.defocus_px);
  RenderedCamera out;
  out.frames.resize(times.size());
  out.poses.resize(times.size());
  std::vector<std::string> errors(times.size());
  std::atomic<size_t> done{0};
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (size_t k = 0; k < times.size(); ++k) {
    const core::Rigid3d deck_from_cam = motion.DeckFromCamera(times[k].exposure_s);
    core::ImageRgb8 image =
        RenderSurveyFrame(scenario, renderer, motion, k, times[k].exposure_s, 1);
    const bool jpeg = scenario.camera.jpeg_quality > 0;
    char name[32];
    std::snprintf(name, sizeof(name), "images/%06zu.%s", k, jpeg ? "jpg" : "png");
    if (options.hold_images) {
      options.hold_images->Hold(name, AsRecorded(scenario, std::move(image)));
    } else {
      const std::vector<std::uint8_t> bytes = EncodeFrame(scenario, image);
      const Status written =
          core::WriteTextFile(cam_dir / name, std::string(bytes.begin(), bytes.end()));
      if (!written.ok()) errors[k] = written.message();
    }
    out.frames[k] = {static_cast<int>(k), times[k].stamp_s, name};
    out.poses[k] = {times[k].stamp_s, deck_from_cam};
    const size_t n = ++done;
    if (options.progress) {
#pragma omp critical(trisense_progress)
      options.progress("render", n, times.size());
    }
  }
  for (const std::string& e : errors) {
    if (!e.empty()) return Status::Error(e);
  }
  return out;
}

}  // namespace

Expected<SimulateSummary> Simulate(const Scenario& scenario, const fs::path& out_dir,
                                   const SimulateOptions& options) {
  const World world(scenario);
  const CartMotion motion(scenario);
  const core::CameraModel camera = ScenarioCamera(scenario);

  Expected<core::StagedDir> dataset = core::StagedDir::Create(out_dir / "dataset");
  if (!dataset.ok()) return dataset.status();
  Expected<core::StagedDir> truth = core::StagedDir::Create(out_dir / "truth");
  if (!truth.ok()) return truth.status();
  const fs::path cam_dir = dataset->path() / "camera";
  if (!options.hold_images) fs::create_directories(cam_dir / "images");

  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  Expected<RenderedCamera> rendered =
      RenderCamera(scenario, world, motion, camera, cam_dir, options, threads);
  if (!rendered.ok()) return rendered.status();
  const std::vector<core::FrameRecord>& frames = rendered->frames;
  const std::vector<core::StampedPose>& poses = rendered->poses;
  TS_RETURN_IF_ERROR(
      core::WriteTextFile(cam_dir / "calib.yaml", core::FormatCalib(CalibratedCamera(scenario))));
  TS_RETURN_IF_ERROR(core::WriteTextFile(cam_dir / "frames.csv", core::FormatFrames(frames)));
  TS_RETURN_IF_ERROR(core::WriteTum(truth->path() / "camera_poses.tum", poses));
  TS_RETURN_IF_ERROR(core::WriteTextFile(truth->path() / "landmarks.yaml", FormatLandmarks(world)));

  // Encoder and GPR.
  if (options.progress) options.progress("gpr", 0, 1);
  const EncoderModel encoder(scenario.encoder, motion.path(), scenario.seed);
  const GprSurvey gpr = SimulateGpr(scenario, world, motion, encoder, threads);
  fs::create_directories(dataset->path() / "gpr");
  TS_RETURN_IF_ERROR(core::WriteDzt(dataset->path() / "gpr" / "line.dzt", gpr.dzt));
  TS_RETURN_IF_ERROR(core::WriteTextFile(dataset->path() / "rig.yaml",
                                         core::FormatRig(CalibratedRig(scenario, motion, world))));
  const std::vector<TrueCrossing> crossings = FindCrossings(world, motion, encoder);
  TS_RETURN_IF_ERROR(
      core::WriteTextFile(truth->path() / "gpr_scans.csv", FormatGprScans(gpr, scenario, world)));
  TS_RETURN_IF_ERROR(core::WriteTextFile(truth->path() / "tssm.csv", FormatTssm(crossings)));
  nlohmann::ordered_json summary_json =
      TruthSummary(scenario, motion, encoder, crossings, frames.size(), gpr.poses.size());
  // The dataset this truth describes; evaluate refuses a fused/ made from another.
  const Expected<std::string> dataset_hash =
      core::DatasetHash(dataset->path(), options.hold_images);
  if (!dataset_hash.ok()) return dataset_hash.status();
  summary_json["dataset_hash"] = *dataset_hash;
  summary_json["seed"] = scenario.seed;
  summary_json["scenario"] = scenario.name;
  TS_RETURN_IF_ERROR(
      core::WriteTextFile(truth->path() / "truth.json", summary_json.dump(2) + "\n"));
  if (options.progress) options.progress("gpr", 1, 1);

  TS_RETURN_IF_ERROR(dataset->Commit());
  TS_RETURN_IF_ERROR(truth->Commit());
  SimulateSummary summary;
  summary.frames = frames.size();
  summary.scans = gpr.poses.size();
  summary.duration_s = motion.duration_s();
  summary.path_length_m = motion.path().length_m();
  return summary;
}

}  // namespace trisense::sim
