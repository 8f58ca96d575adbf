// vo: the camera track and the map, from trisense's VO or an import.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/fusion/fused_outputs.h"
#include "core/fusion/stages.h"
#include "core/io/camera_dataset.h"
#include "core/io/file_util.h"
#include "core/vo/vo_dataset.h"
#include "core/vo/vo_import.h"

namespace trisense::core {

// vo: the camera track C and the map points, from our VO or an import.
namespace {

// What an imported VO lacked, said as warnings.
void WarnOfImport(FusionRun& r) {
  const nlohmann::json& in = r.report["vo"]["import"];
  if (in["map_points"] == 0)
    Warn(r,
         "the import has no map (trajectory only): eq. (10) has no reprojections "
         "and holds the frames by their imported relative poses");
  else if (in["frames_with_observations"].get<int>() < in["frames_posed"].get<int>())
    Warn(r, "the import has observations in " +
                std::to_string(in["frames_with_observations"].get<int>()) + " of " +
                std::to_string(in["frames_posed"].get<int>()) +
                " posed frames (keyframes only?): the others are held by their "
                "imported relative poses");
}

// The posed frames as the track, the map, and each frame's observations for
// eq. (10): every frame brings a spread-out subset of its observations to
// C, keyframes a larger one (enough to hold the pose and the map, and the
// problem small: the reprojections are most of eq. (10)'s cost).
void TrackFromVo(const FusionOptions& options, State& s) {
  s.track_of_frame.assign(s.vo.frames.size(), -1);
  for (size_t f = 0; f < s.vo.frames.size(); ++f) {
    if (!s.vo.frames[f].has_pose()) continue;
    s.track_of_frame[f] = static_cast<int>(s.track.frame.size());
    s.track.frame.push_back(static_cast<int>(f));
    s.track.t_s.push_back(s.vo.frames[f].t_s);
    s.track.cam_from_world.push_back(s.vo.frames[f].cam_from_world);
    s.track.map.push_back(s.vo.frames[f].map);
  }
  s.points = s.vo.points;
  s.anchor.assign(s.points.size(), -1);
  for (size_t k = 0; k < s.track.frame.size(); ++k) {
    const FrameResult& f = s.vo.frames[s.track.frame[k]];
    const size_t wanted =
        static_cast<size_t>(f.keyframe ? options.optimize.observations_per_keyframe
                                       : options.optimize.observations_per_frame);
    const size_t stride = std::max<size_t>(1, f.observations.size() / wanted);
    for (size_t i = 0; i < f.observations.size(); ++i) {
      const FrameObservation& o = f.observations[i];
      if (s.anchor[o.point] < 0) s.anchor[o.point] = static_cast<int>(k);
      if (i % stride == 0)
        s.observations.push_back({static_cast<int>(k), o.point, o.normalized, o.sigma_px});
    }
  }
}

}  // namespace

Expected<StageOutcome> VoStage(FusionRun& r) {
  const auto t0 = std::chrono::steady_clock::now();
  State& s = r.s;
  const FusionOptions& options = r.options;
  // Each image is read once: the plates are detected in it while the VO
  // has it, and that time is image_edges'.
  r.s.sightings.assign(r.frames.size(), {});
  const FrameImageFn detect = [&](size_t f, const cv::Mat& bgr) {
    const auto start = std::chrono::steady_clock::now();
    cv::Mat plates;
    r.s.sightings[f] = DetectPlates(bgr, s.camera, s.rig.landmarks, options.image_edges, &plates);
    // A plate stands off the deck: the VO leaves it out of the deck's shape.
    if (!plates.empty()) {
      const int grow = static_cast<int>(std::lround(6.0 * s.camera.PixelScale()));
      cv::dilate(plates, plates,
                 cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * grow + 1, 2 * grow + 1)));
    }
    r.s.detect_s += Since(start);
    return plates;
  };
  Expected<VoResult> vo = options.vo_import.empty()
                              ? RunVisualOdometry(
                                    r.dataset, options.vo,
                                    [&](size_t d, size_t n) {
                                      if (r.progress) r.progress("vo", d, n);
                                    },
                                    detect, r.held_images)
                              : ImportVisualOdometry(options.vo_import, s.camera, r.frames);
  if (!vo.ok()) return vo.status();
  r.s.detected = options.vo_import.empty();
  s.vo = std::move(*vo);
  // The VO refined the lens (core/vo/lens_refinement.h): the plates seen
  // through calib.yaml's are seen again through it, and the later stages use it.
  if (s.vo.camera.k1 != s.camera.k1 || s.vo.camera.k2 != s.camera.k2) {
    for (std::vector<PlateSighting>& frame : r.s.sightings) {
      for (PlateSighting& sighting : frame) Relens(sighting, s.camera, s.vo.camera);
    }
    s.camera = s.vo.camera;
  }
  TS_RETURN_IF_ERROR(WriteTextFile(r.fused / "camera_calib.yaml", FormatCalib(s.camera)));
  r.summary.vo = s.vo.stats;
  r.report["vo"] = VoJson(s.vo.stats, !options.vo_import.empty());
  if (!options.vo_import.empty()) {
    r.report["vo"]["import"] = ImportJson(s.vo);
    WarnOfImport(r);
  }
  r.stages["vo"] = {{"wall_s", Since(t0) - r.s.detect_s}};
  TS_RETURN_IF_ERROR(WriteVoTrajectory(r.fused / "vo_trajectory.tum", s.vo));
  TS_RETURN_IF_ERROR(WriteVoFrames(r.fused / "vo_frames.csv", s.vo));
  TrackFromVo(options, s);
  if (s.vo.stats.map_frames.size() > 1)
    Warn(r, "the visual odometry ended with " + std::to_string(s.vo.stats.map_frames.size()) +
                " maps that no place tied together: across each border the track runs on as "
                "the lost track's motion placed the new map, and the encoder gives its length");
  if (s.track.frame.size() < 2)
    return StageOutcome::Stop("visual odometry tracked fewer than two frames");
  return StageOutcome::GoOn();
}

}  // namespace trisense::core
