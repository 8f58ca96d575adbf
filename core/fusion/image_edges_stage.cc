// image_edges: the plates in the images, associated across frames and
// triangulated (the plate map).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/fusion/fused_outputs.h"
#include "core/fusion/stages.h"
#include "core/io/camera_dataset.h"
#include "core/io/file_util.h"
#include "core/vo/pose_triangulation.h"
#include "core/vo/vo_dataset.h"

namespace trisense::core {

namespace fs = std::filesystem;

namespace {

// Fewer map points than this and the deck plane is fitted to points
// triangulated from the images with the poses instead.
constexpr size_t kMinDeckPoints = 50;

}  // namespace

// image_edges: the plates in each posed frame, associated across frames and
// triangulated (the plate map).
Expected<StageOutcome> ImageEdgesStage(FusionRun& r) {
  const auto t0 = std::chrono::steady_clock::now();
  State& s = r.s;
  std::vector<std::vector<PlateSighting>>& sightings = r.s.sightings;
  sightings.resize(r.frames.size());
  int sighted = 0;
  for (size_t f = 0; f < r.frames.size(); ++f) {
    if (s.track_of_frame[f] < 0) {
      sightings[f].clear();
      continue;
    }
    if (!r.s.detected) {  // an imported VO read no image
      const Expected<cv::Mat> bgr =
          ReadFrameBgr(r.dataset / "camera", r.frames[f].file, r.held_images);
      if (!bgr.ok()) return bgr.status();
      sightings[f] = DetectPlates(*bgr, s.camera, s.rig.landmarks, r.options.image_edges);
      if (r.progress) r.progress("edges", f + 1, r.frames.size());
    }
    sighted += static_cast<int>(sightings[f].size());
  }
  std::vector<char> has;
  const std::vector<Rigid3d> poses = FramePoses(s, &has);
  std::vector<Eigen::Vector3d> deck;
  for (const Eigen::Vector3d& p : s.points) {
    if (p.allFinite()) deck.push_back(p);
  }
  // An import without a map: the deck from features triangulated with its poses.
  size_t triangulated = 0;
  if (deck.size() < kMinDeckPoints) {
    Expected<std::vector<Eigen::Vector3d>> points =
        TriangulateWithPoses(r.dataset / "camera", r.frames, s.vo, r.options.vo.extractor,
                             r.options.vo.pose_triangulation);
    if (!points.ok()) return points.status();
    Warn(r, "the visual odometry brought " + std::to_string(deck.size()) +
                " map points: the deck plane is fitted to " + std::to_string(points->size()) +
                " points triangulated from the images with its poses");
    deck = std::move(*points);
    triangulated = deck.size();
  }
  s.plates = AssociatePlates(sightings, poses, has, deck);
  TriangulatePlates(s.plates, poses);
  int edges = 0, local_planes = 0;
  for (const PlateEdges& p : s.plates.plates) {
    for (const EdgeLine& e : p.edges) edges += e.valid;
  }
  for (const DeckPlane& d : s.plates.frame_deck) local_planes += d.local;
  r.stages["image_edges"] = {{"wall_s", Since(t0) + r.s.detect_s},
                             {"sightings", sighted},
                             {"plates", s.plates.plates.size()},
                             {"edge_lines", edges},
                             {"frames_on_a_local_deck_plane", local_planes},
                             {"deck_points_triangulated", triangulated}};
  TS_RETURN_IF_ERROR(
      WriteFrameOverlays(r.fused / "frame_overlays.csv", s.camera, s.vo, sightings, s.plates));
  if (edges == 0) return StageOutcome::Stop("no plate edges found in the images");
  return StageOutcome::GoOn();
}

}  // namespace trisense::core
