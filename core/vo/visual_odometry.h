#pragma once
// Monocular visual odometry for the survey camera (what ORB-SLAM2 gives the
// paper): ORB features spread over the image, two-view initialisation that
// handles a planar deck, tracking by a motion model and projection into the
// local map, a pose refined robustly, keyframes with triangulation, fusion
// and local bundle adjustment, relocalisation when the track is lost, place
// recognition when a later pass sees the same deck, and a final global
// bundle adjustment. One map and one scale for the whole survey. The world
// frame is the first camera's; the scale is arbitrary (median depth of the
// first keyframe = 1).

#include <set>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/io/option_keys.h"
#include "core/vo/bundle_adjustment.h"
#include "core/vo/features.h"
#include "core/vo/local_mapping.h"
#include "core/vo/map.h"
#include "core/vo/pose_optimizer.h"
#include "core/vo/pose_triangulation.h"
#include "core/vo/projection_matching.h"
#include "core/vo/relocalization.h"
#include "core/vo/rolling_shutter.h"
#include "core/vo/two_view.h"

namespace trisense::core {

// Tracking a frame against its local map (VisualOdometry::Refine): a wide
// search around the predicted pose (`search`), wider still when it finds
// fewer than `fallback_below` matches, the pose refined, then a narrow search
// around the refined pose and the pose refined again. Radii in pixels of a
// 640 px wide image.
struct TrackingOptions {
  ProjectionSearchOptions search = {15.0, 64, 0.8};
  double narrow_radius_px = 6.0;
  double fallback_radius_px = 35.0;
  int fallback_below = 10;
  int min_matches = 6;  // fewer and the pose is not refined
  PoseOptimizerOptions pose;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v.Group("search", o.search);
    v({"narrow_radius_px", "px", "radius of the second search, around the refined pose", 0.5, 500},
      o.narrow_radius_px);
    v({"fallback_radius_px", "px", "radius of the first search when it found too few", 0.5, 500},
      o.fallback_radius_px);
    v({"fallback_below", "", "matches below which the first search widens", 0, 1000},
      o.fallback_below);
    v({"min_matches", "", "matches a pose refinement needs", 3, 1000}, o.min_matches);
    v.Group("pose", o.pose);
  }
  Status Check() const { return CheckOptions(*this); }
};

struct VoOptions {
  ExtractorOptions extractor;
  TwoViewOptions two_view;
  TrackingOptions tracking;
  RelocalizationOptions relocalization;
  LocalMappingOptions mapping;
  BundleAdjustmentOptions bundle_adjustment;
  PoseTriangulationOptions pose_triangulation;  // an import's points, when it brings no map
  int init_max_gap = 12;  // frames tried against one reference before moving it on
  int min_tracked = 25;   // inliers below this and the track is lost
  double keyframe_baseline =
      0.15;  // new keyframe after this translation, as a fraction of scene depth
  double keyframe_rotation_deg = 8.0;  // or after this rotation
  double keyframe_track_ratio =
      0.6;               // or when fewer than this share of the last keyframe's points are tracked
  int local_window = 7;  // keyframes refined by local bundle adjustment
  int triangulation_neighbours = 3;  // earlier keyframes to triangulate new points with
  double near_radius = 0.6;   // keyframes whose centres lie within this x depth join the local map
  int recent_keyframes = 10;  // the local map always holds the points of these
  int local_ba_iterations = 6;
  int global_ba_iterations = 15;
  int place_recognition_min_inliers = 50;
  // Frames the track may be lost (tracking and relocalisation both failed)
  // before a new map is started where the old one's motion predicts the
  // camera; the maps are merged when a place ties them.
  int new_map_after_lost = 1;
  int merge_min_points = 12;  // 3D point pairs a merge's similarity is estimated from
  // The lens's k1 from the deck's dome (core/vo/lens_refinement.h): first
  // after `lens_keyframes` keyframes, again before the final adjustment.
  bool refine_lens = true;
  int lens_keyframes = 20;
  int lens_rounds = 3;  // measure, correct, adjust: at most this many times each

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v.Group("extractor", o.extractor);
    v.Group("two_view", o.two_view);
    v.Group("tracking", o.tracking);
    v.Group("relocalization", o.relocalization);
    v.Group("mapping", o.mapping);
    v.Group("bundle_adjustment", o.bundle_adjustment);
    v.Group("pose_triangulation", o.pose_triangulation);
    v({"init_max_gap", "frames", "frames tried against one initialisation reference", 1, 100},
      o.init_max_gap);
    v({"min_tracked", "", "inliers below this and the track is lost", 6, 1000}, o.min_tracked);
    v({"keyframe_baseline", "", "new keyframe after this translation / scene depth", 0.01, 2.0},
      o.keyframe_baseline);
    v({"keyframe_rotation_deg", "deg", "or after this rotation", 0.1, 90}, o.keyframe_rotation_deg);
    v({"keyframe_track_ratio", "", "or below this share of the last keyframe's points tracked",
       0.05, 1.0},
      o.keyframe_track_ratio);
    v({"local_window", "keyframes", "keyframes refined by local bundle adjustment", 2, 100},
      o.local_window);
    v({"triangulation_neighbours", "keyframes",
       "earlier keyframes new points are triangulated with", 1, 20},
      o.triangulation_neighbours);
    v({"near_radius", "", "keyframes within this x depth join the local map", 0.0, 10.0},
      o.near_radius);
    v({"recent_keyframes", "keyframes", "the local map always holds their points", 1, 100},
      o.recent_keyframes);
    v({"local_ba_iterations", "", "Levenberg-Marquardt iterations of local BA", 0, 100},
      o.local_ba_iterations);
    v({"global_ba_iterations", "", "iterations of the final global BA", 0, 200},
      o.global_ba_iterations);
    v({"place_recognition_min_inliers", "", "inliers a relocalisation needs", 6, 1000},
      o.place_recognition_min_inliers);
    v({"new_map_after_lost", "frames",
       "lost frames (tracking and relocalisation failed) before a new map starts", 1, 1000},
      o.new_map_after_lost);
    v({"merge_min_points", "", "point pairs the similarity between two maps needs", 3, 1000},
      o.merge_min_points);
    v({"refine_lens", "", "correct the lens's k1 by the dome it puts on the deck"}, o.refine_lens);
    v({"lens_keyframes", "keyframes", "the lens is first refined after this many keyframes", 5,
       1000},
      o.lens_keyframes);
    v({"lens_rounds", "", "measure-correct-adjust rounds of each lens refinement", 1, 10},
      o.lens_rounds);
  }
  Status Check() const { return CheckOptions(*this); }
};

enum class FrameStatus { kTracked, kRelocalized, kLost, kNotInitialized };
const char* ToString(FrameStatus status);

// An image observation of a map point in one frame.
struct FrameObservation {
  int point = 0;
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero();  // undistorted x/z, y/z
  double sigma_px = 1.0;
};

struct FrameResult {
  int index = 0;
  double t_s = 0.0;
  FrameStatus status = FrameStatus::kNotInitialized;
  int map = 0;  // the map its pose is in (0, 1, ... in order of their first frame; see VoStats)
  Rigid3d cam_from_world;  // valid unless lost or not initialised
  bool keyframe = false;
  std::vector<FrameObservation> observations;  // inliers after the final refinement

  bool has_pose() const {
    return status == FrameStatus::kTracked || status == FrameStatus::kRelocalized;
  }
};

// Where a later view tied the map to an earlier part of it (a loop) or to
// another map (a merge): the keyframes on each side and the correction.
struct MapJoin {
  std::string kind;         // "loop" or "merge"
  int frame = 0;            // the camera frame of the keyframe that recognised the place
  int with_frame = 0;       // the camera frame of the keyframe it recognised
  int frames_before = 0;    // frames of the older side (the map, or the loop's start)
  int frames_after = 0;     // frames of the newer side (the other map, or the loop)
  double correction = 0.0;  // how far the recognising keyframe moved (map units)
  double scale = 1.0;       // the merge's scale from the newer map to the older
  double seconds = 0.0;
};

struct VoStats {
  int frames = 0;
  int tracked = 0;  // frames with a pose
  int keyframes = 0;
  int points = 0;
  int initializations = 0;  // two-view initialisations attempted before success
  int relocalizations = 0;
  int place_recognitions = 0;  // later passes joined to earlier map points
  int maps_started = 1;        // 1 + the new maps the lost track started
  int maps_merged = 0;
  int loops_closed = 0;
  std::vector<MapJoin> joins;                   // each merge and loop closure
  std::vector<int> map_frames;                  // frames with a pose in each final map
  std::vector<std::pair<int, int>> lost_spans;  // [first, last] frames without a pose
  int ba_solves = 0;            // bundle adjustments run (local, global and at initialisation)
  int ba_outliers_removed = 0;  // observations they dropped by the chi-square test
  double extract_wall_s = 0.0, track_wall_s = 0.0, mapping_wall_s = 0.0, global_ba_wall_s = 0.0,
         wall_s = 0.0;
  double ba_wall_s = 0.0;  // all bundle adjustments, a part of track_wall_s and mapping_wall_s
  // The lens refinement: calib.yaml's k1, the one used at the end, and the
  // dome's curvature (core/vo/lens_refinement.h) before and after.
  double k1_calibrated = 0.0, k1_refined = 0.0;
  double k2_calibrated = 0.0, k2_refined = 0.0;
  double dome_before = 0.0, dome_after = 0.0;
  int lens_refinements = 0;
  double lens_wall_s = 0.0;
};

struct VoResult {
  std::string system = "trisense";  // or the external SLAM system an import came from
  CameraModel camera;
  std::vector<FrameResult> frames;
  std::vector<Eigen::Vector3d> points;  // by point id; unused ids hold NaN
  VoStats stats;
};

class VisualOdometry {
 public:
  VisualOdometry(const CameraModel& camera, const VoOptions& options);
  // Frames must come in time order. `off_surface` (optional, CV_8U, the
  // image's size): non-zero where something stands off the surface (the
  // plates), so that the surface's shape (the lens refinement) leaves it out.
  void AddFrame(int index, double t_s, const cv::Mat& gray, const cv::Mat& off_surface = {});
  // Global bundle adjustment, final per-frame refinement, world = first camera.
  VoResult Finish();

  const Map& map() const { return map_; }

 private:
  struct FrameData {
    int index;
    double t_s;
    Features features;
    FrameStatus status = FrameStatus::kNotInitialized;
    Rigid3d cam_from_world;
    int keyframe = -1;
    int ref_keyframe = -1;  // the keyframe it was tracked after; it moves with it (Adjust)
    FrameMotion motion;     // what its rolling shutter was corrected for (known: false if nothing)
  };

  void TryInitialize(int current);
  // Where the old map's motion predicts the camera of `frame`, and the old
  // map's depth (identity and 1 when there is no motion to continue).
  Rigid3d PredictedPose(int frame, double* depth) const;
  // The two views of a new map as its first keyframes, tracked, and the
  // frames between them tracked from poses interpolated between the two.
  void AdoptInitialPair(int base, int ref, int current);
  // A new map from `current` on, placed where the old map's motion predicts.
  void StartNewMap(int current);
  // The map (union of merged segments) a segment belongs to.
  int Root(int segment) const;
  int RootOf(int kf) const { return Root(map_.keyframes()[kf].segment); }
  // Keyframes first..last (clamped) but each map's two gauge keyframes.
  std::set<int> Free(int first, int last) const;
  // Brings the current map into `old_kf`'s by the similarity that keyframe
  // `kf`'s view of both gives (loc: kf localised against old_kf); false if
  // too few points pair up.
  bool MergeMaps(int kf, int old_kf, const Localization& loc);
  bool Track(int current);
  bool TrackFrom(int current, const Rigid3d& guess, bool relocalized);
  bool Relocalize(int current);
  void MaybeAddKeyframe(int current);
  void PlaceRecognition(int kf);
  // Counts a loop when keyframe kf first sees again the points of keyframes
  // made long before (an earlier pass or lane), as tracking found them.
  void NoteLoop(int kf);
  // Spreads the correction place recognition found for kf (localised against
  // old_kf) over the keyframes between them, and their points.
  void SpreadLoopCorrection(int kf, int old_kf, const Localization& loc);
  // The local map's keyframes around `centre` in map `root` (-1: the current one's).
  std::vector<int> LocalKeyframes(const Eigen::Vector3d& centre, int root = -1) const;
  std::vector<int> PointsOf(const std::vector<int>& keyframes) const;
  std::vector<FrameObservation> Refine(FrameData& frame, const Rigid3d& guess, int* inliers);
  // Bundle adjustment of the keyframes in `free`, counted in the stats.
  void Adjust(const std::set<int>& free, int max_iterations);
  // Corrects the lens's k1 by the map's dome, renormalises every feature and
  // adjusts the whole map, in rounds (VoOptions::lens_rounds).
  void RefineLens(int max_iterations);
  // Every frame's features again from their pixels through the current lens
  // and each frame's motion; the keyframes' copies too.
  void UndistortAll();
  // Under a rolling shutter, each posed frame's motion from its neighbours'
  // poses (central differences), then UndistortAll.
  void ReestimateMotion();
  // Finish's steps: a bundle adjustment of every map; every frame against the
  // final maps (keyframes take their optimised pose, the tracked are refined
  // in their own map, the lost tried again against the keyframes nearest in
  // time); the first posed camera's pose, whose frame becomes the world
  // frame; and each frame's result, with the maps numbered by their first
  // frame and the lost spans counted.
  void AdjustAll();
  void LocalizeAllAtEnd();
  void RelocalizeAtEnd(FrameData& f);
  Rigid3d FirstPose() const;
  void AddFrameResults(const Rigid3d& old_from_world, VoResult& result);

  CameraModel camera_;
  VoOptions options_;
  Map map_;
  std::vector<FrameData> frames_;
  int init_reference_ = -1;
  bool initializing_ = true;               // the current map waits for its two-view initialisation
  int segment_ = 0;                        // the segment (map) new keyframes join
  std::vector<int> segment_parent_ = {0};  // union-find of merged segments
  std::vector<int> gauge_ = {0};           // per root: its first keyframe (it and the next fixed)
  int lost_run_ = 0;
  bool in_loop_ = false;  // the last keyframe saw points made long before
  // The old map's last motion, to place a new map where it predicts.
  struct Guess {
    bool known = false;
    Rigid3d from, to;
    double t_from = 0.0, t_to = 0.0, depth = 1.0;
  } guess_;
  int last_keyframe_ = -1;
  int last_keyframe_tracked_ = 0;
  int last_tracked_ = -1;
  int prev_tracked_ = -1;
  bool lens_refined_ = false;
  double scene_depth_ = 1.0;
  std::vector<std::vector<std::pair<int, int>>>
      frame_matches_;  // per frame: (point, keypoint) inliers
  VoStats stats_;
};

}  // namespace trisense::core
