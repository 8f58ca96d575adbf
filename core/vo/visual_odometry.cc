#include "core/vo/visual_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "core/geometry/alignment.h"
#include "core/io/check.h"
#include "core/stats/order_statistics.h"
#include "core/vo/bundle_adjustment.h"
#include "core/vo/lens_refinement.h"
#include "core/vo/local_mapping.h"
#include "core/vo/pose_optimizer.h"
#include "core/vo/projection_matching.h"
#include "core/vo/relocalization.h"

namespace trisense::core {

namespace {

// How much further than its near radius a keyframe looks for another map:
// a new map starts where the old one's motion predicts, which a gap of a few
// seconds leaves tens of centimetres off.
constexpr double kMergeReach = 3.0;

// A new map continues the mean motion of the old one's last second.
constexpr double kGuessWindowS = 1.0;

// The lens is refined from at least this many keyframes' domes, and only
// by a dome this many standard errors from none.
constexpr int kLensMinKeyframes = 15;
constexpr double kLensSigmas = 3.0;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

const char* ToString(FrameStatus status) {
  switch (status) {
    case FrameStatus::kTracked:
      return "tracked";
    case FrameStatus::kRelocalized:
      return "relocalized";
    case FrameStatus::kLost:
      return "lost";
    case FrameStatus::kNotInitialized:
      return "not_initialized";
  }
  return "unknown";
}

VisualOdometry::VisualOdometry(const CameraModel& camera, const VoOptions& options)
    : camera_(camera), options_(options) {
  stats_.k1_calibrated = stats_.k1_refined = camera.k1;
  stats_.k2_calibrated = stats_.k2_refined = camera.k2;
}

void VisualOdometry::AddFrame(int index, double t_s, const cv::Mat& gray,
                              const cv::Mat& off_surface) {
  const auto start = std::chrono::steady_clock::now();
  FrameData f;
  f.index = index;
  f.t_s = t_s;
  f.features = ExtractFeatures(gray, camera_, options_.extractor);
  if (!off_surface.empty()) {
    f.features.off_surface.assign(f.features.size(), 0);
    for (size_t i = 0; i < f.features.size(); ++i) {
      const cv::Point p(static_cast<int>(f.features.keypoints[i].pt.x + 0.5f),
                        static_cast<int>(f.features.keypoints[i].pt.y + 0.5f));
      if (p.x >= 0 && p.y >= 0 && p.x < off_surface.cols && p.y < off_surface.rows)
        f.features.off_surface[i] = off_surface.at<std::uint8_t>(p) != 0;
    }
  }
  // A rolling shutter: the keypoints moved to the frame's moment by the
  // motion the last two tracked frames predict (constant velocity).
  if (camera_.rolling_shutter_s > 0.0 && prev_tracked_ >= 0 && last_tracked_ > prev_tracked_) {
    f.motion =
        MotionBetween(frames_[prev_tracked_].cam_from_world, frames_[last_tracked_].cam_from_world,
                      frames_[last_tracked_].t_s - frames_[prev_tracked_].t_s, scene_depth_);
    Undistort(f.features, camera_, f.motion);
  }
  stats_.extract_wall_s += Seconds(start);
  frames_.push_back(std::move(f));
  frame_matches_.emplace_back();
  const int current = static_cast<int>(frames_.size()) - 1;
  const auto track_start = std::chrono::steady_clock::now();
  const double mapping_before = stats_.mapping_wall_s;
  if (initializing_) {
    TryInitialize(current);
  } else if (!Track(current) && !Relocalize(current)) {
    frames_[current].status = FrameStatus::kLost;
    if (++lost_run_ >= options_.new_map_after_lost) StartNewMap(current);
  } else {
    lost_run_ = 0;
  }
  stats_.track_wall_s += Seconds(track_start) - (stats_.mapping_wall_s - mapping_before);
}

void VisualOdometry::TryInitialize(int current) {
  if (init_reference_ < 0) {
    init_reference_ = current;
    return;
  }
  if (current - init_reference_ > options_.init_max_gap) {
    // No motion that explains the pair: start again from a later reference.
    init_reference_ = current - 1;
    ++stats_.initializations;
    return;
  }
  const int ref = init_reference_;
  const TwoViewResult r = InitializeTwoView(frames_[ref].features, frames_[current].features,
                                            camera_, options_.two_view);
  if (!r.ok) {
    // The reference is out of this view's reach: later views see even less of it.
    if (r.out_of_reach) {
      init_reference_ = current;
      ++stats_.initializations;
    }
    return;
  }
  ++stats_.initializations;
  // In the reference camera's frame first: scale by the median depth of the
  // first view's points.
  std::vector<double> depths;
  for (const Eigen::Vector3d& x : r.points) depths.push_back(x.z());
  const double scale = 1.0 / Median(depths);
  const int base = static_cast<int>(map_.keyframes().size());
  const size_t first_point = map_.points().size();
  const Rigid3d second(r.cam2_from_cam1.rotation, scale * r.cam2_from_cam1.translation);
  map_.AddKeyframe(frames_[ref].index, Rigid3d(), frames_[ref].features, segment_);
  map_.AddKeyframe(frames_[current].index, second, frames_[current].features, segment_);
  for (size_t i = 0; i < r.points.size(); ++i)
    map_.AddPoint(scale * r.points[i],
                  {{base, r.matches[i].first}, {base + 1, r.matches[i].second}});
  // Only the second keyframe moves; its baseline then sets the scale.
  Adjust({base + 1}, 20);
  // The first map: W is its first camera, its scale the first view's median
  // depth = 1. A later one starts where the old map's motion predicts the
  // reference camera, at the old map's depth, so that the track runs on.
  double depth_target = 1.0;
  const Rigid3d ref_from_world = base > 0 ? PredictedPose(ref, &depth_target) : Rigid3d();
  const double f = depth_target / MedianDepth(map_, base);
  const Rigid3d world_from_ref = ref_from_world.Inverse();
  for (size_t i = first_point; i < map_.points().size(); ++i)
    map_.points()[i].xyz = world_from_ref * (f * map_.points()[i].xyz);
  Rigid3d& cam2 = map_.keyframes()[base + 1].cam_from_world;
  cam2 = Rigid3d(cam2.rotation, f * cam2.translation) * ref_from_world;
  map_.keyframes()[base].cam_from_world = ref_from_world;
  gauge_[Root(segment_)] = base;
  initializing_ = false;
  scene_depth_ = depth_target;
  AdoptInitialPair(base, ref, current);
}

Rigid3d VisualOdometry::PredictedPose(int frame, double* depth) const {
  if (!guess_.known) return Rigid3d();
  // The last view's rotation (a cart holds its heading), its centre moved
  // on by the mean velocity of the last second: extrapolating the rotation
  // over a gap of seconds turns the new map by degrees.
  const Eigen::Vector3d from = guess_.from.Inverse().translation;
  const Eigen::Vector3d to = guess_.to.Inverse().translation;
  const Eigen::Vector3d velocity = (to - from) / (guess_.t_to - guess_.t_from);
  const Eigen::Vector3d centre = to + velocity * (frames_[frame].t_s - guess_.t_to);
  *depth = guess_.depth;
  return Rigid3d(guess_.to.rotation, -(guess_.to.rotation * centre));
}

void VisualOdometry::AdoptInitialPair(int base, int ref, int current) {
  for (int k : {base, base + 1}) {
    FrameData& fr = frames_[k == base ? ref : current];
    fr.status = FrameStatus::kTracked;
    fr.cam_from_world = map_.keyframes()[k].cam_from_world;
    fr.keyframe = k;
    std::vector<std::pair<int, int>>& m = frame_matches_[k == base ? ref : current];
    const Keyframe& kf = map_.keyframes()[k];
    for (size_t i = 0; i < kf.point_of.size(); ++i) {
      if (kf.point_of[i] >= 0) m.push_back({kf.point_of[i], static_cast<int>(i)});
    }
  }
  last_keyframe_ = base + 1;
  last_keyframe_tracked_ = static_cast<int>(frame_matches_[current].size());
  // The frames between the two views, from poses interpolated between them
  // (last_tracked_ is already the second view, so they add no keyframes).
  last_tracked_ = current;
  for (int j = ref + 1; j < current; ++j) {
    const double a = static_cast<double>(j - ref) / (current - ref);
    TrackFrom(j, Interpolate(frames_[ref].cam_from_world, frames_[current].cam_from_world, a),
              false);
  }
  prev_tracked_ =
      current - 1 > ref && frames_[current - 1].status == FrameStatus::kTracked ? current - 1 : ref;
}

void VisualOdometry::StartNewMap(int current) {
  // The last tracked frame, and the earliest of the tracked frames within a
  // second before it (in its map): the motion the new map continues.
  int from = prev_tracked_;
  if (last_tracked_ >= 0) {
    for (int j = last_tracked_ - 1; j >= 0; --j) {
      const FrameData& fj = frames_[j];
      if (frames_[last_tracked_].t_s - fj.t_s > kGuessWindowS) break;
      const bool posed =
          fj.status == FrameStatus::kTracked || fj.status == FrameStatus::kRelocalized;
      if (posed && fj.ref_keyframe >= 0 && RootOf(fj.ref_keyframe) == Root(segment_)) from = j;
    }
  }
  guess_.known = last_tracked_ >= 0 && from >= 0 && from < last_tracked_;
  if (guess_.known) {
    guess_.from = frames_[from].cam_from_world;
    guess_.to = frames_[last_tracked_].cam_from_world;
    guess_.t_from = frames_[from].t_s;
    guess_.t_to = frames_[last_tracked_].t_s;
    guess_.depth = scene_depth_;
  }
  segment_ = static_cast<int>(segment_parent_.size());
  segment_parent_.push_back(segment_);
  gauge_.push_back(-1);
  initializing_ = true;
  init_reference_ = current;
  last_tracked_ = prev_tracked_ = -1;
  lost_run_ = 0;
  ++stats_.maps_started;
}

int VisualOdometry::Root(int segment) const {
  while (segment_parent_[segment] != segment) segment = segment_parent_[segment];
  return segment;
}

std::set<int> VisualOdometry::Free(int first, int last) const {
  std::set<int> free;
  for (int k = std::max(0, first); k <= last; ++k) {
    const int g = gauge_[RootOf(k)];
    if (k != g && k != g + 1) free.insert(k);
  }
  return free;
}

bool VisualOdometry::Track(int current) {
  if (last_tracked_ < 0) return false;
  const Rigid3d& last = frames_[last_tracked_].cam_from_world;
  Rigid3d guess = last;
  if (prev_tracked_ >= 0 && last_tracked_ == current - 1) {
    guess = ExtrapolateConstantVelocity(frames_[prev_tracked_].cam_from_world,
                                        frames_[prev_tracked_].t_s, last,
                                        frames_[last_tracked_].t_s, frames_[current].t_s);
  }
  return TrackFrom(current, guess, false);
}

std::vector<int> VisualOdometry::LocalKeyframes(const Eigen::Vector3d& centre, int root) const {
  std::set<int> kfs;
  const int n = static_cast<int>(map_.keyframes().size());
  if (root < 0) root = Root(segment_);
  for (int k = std::max(0, n - options_.recent_keyframes); k < n; ++k) {
    if (RootOf(k) == root) kfs.insert(k);
  }
  const double radius = options_.near_radius * scene_depth_;
  for (const Keyframe& kf : map_.keyframes()) {
    if (Root(kf.segment) == root && (kf.Centre() - centre).norm() < radius) kfs.insert(kf.id);
  }
  return {kfs.begin(), kfs.end()};
}

std::vector<int> VisualOdometry::PointsOf(const std::vector<int>& keyframes) const {
  std::vector<char> seen(map_.points().size(), 0);
  std::vector<int> ids;
  for (int k : keyframes) {
    for (int id : map_.keyframes()[k].point_of) {
      if (id >= 0 && !seen[id] && !map_.points()[id].bad) {
        seen[id] = 1;
        ids.push_back(id);
      }
    }
  }
  return ids;
}

std::vector<FrameObservation> VisualOdometry::Refine(FrameData& frame, const Rigid3d& guess,
                                                     int* inliers) {
  const int own = frame.keyframe >= 0 ? frame.keyframe : frame.ref_keyframe;
  const std::vector<int> points =
      PointsOf(LocalKeyframes(guess.Inverse().translation, own >= 0 ? RootOf(own) : -1));
  const TrackingOptions& t = options_.tracking;
  Rigid3d pose = guess;
  std::vector<ProjectedMatch> matches;
  std::vector<PoseObservation> obs;
  // Wide search first, then a narrow one around the refined pose.
  for (const bool wide : {true, false}) {
    ProjectionSearchOptions o = t.search;
    if (!wide) o.radius_px = t.narrow_radius_px;
    matches = SearchByProjection(map_, points, frame.features, pose, camera_, o);
    if (wide && static_cast<int>(matches.size()) < t.fallback_below) {
      o.radius_px = t.fallback_radius_px;
      matches = SearchByProjection(map_, points, frame.features, pose, camera_, o);
    }
    obs.clear();
    for (const ProjectedMatch& m : matches) {
      obs.push_back({map_.points()[m.point].xyz, frame.features.normalized[m.keypoint],
                     frame.features.SigmaPx(m.keypoint), true});
    }
    if (static_cast<int>(obs.size()) < t.min_matches) break;
    OptimizePose(pose, obs, camera_, t.pose);
  }
  std::vector<FrameObservation> out;
  for (size_t i = 0; i < obs.size(); ++i) {
    if (obs[i].inlier) out.push_back({matches[i].point, obs[i].normalized, obs[i].sigma_px});
  }
  *inliers = static_cast<int>(out.size());
  frame.cam_from_world = pose;
  frame_matches_.resize(frames_.size());
  const int index = static_cast<int>(&frame - frames_.data());
  frame_matches_[index].clear();
  for (size_t i = 0; i < obs.size(); ++i) {
    if (obs[i].inlier) frame_matches_[index].push_back({matches[i].point, matches[i].keypoint});
  }
  return out;
}

bool VisualOdometry::TrackFrom(int current, const Rigid3d& guess, bool relocalized) {
  FrameData& f = frames_[current];
  const Rigid3d before = f.cam_from_world;
  int inliers = 0;
  const std::vector<FrameObservation> obs = Refine(f, guess, &inliers);
  if (inliers < options_.min_tracked) {
    f.cam_from_world = before;
    frame_matches_[current].clear();
    return false;
  }
  for (const FrameObservation& o : obs) ++map_.points()[o.point].found;
  // Points that projected into the view but were not found count against themselves.
  for (int id : PointsOf(LocalKeyframes(f.cam_from_world.Inverse().translation))) {
    const Eigen::Vector3d c = f.cam_from_world * map_.points()[id].xyz;
    if (c.z() <= 0) continue;
    const std::optional<Eigen::Vector2d> px = camera_.Project(c);
    if (px && camera_.InImage(*px, 2.0)) ++map_.points()[id].visible;
  }
  f.status = relocalized ? FrameStatus::kRelocalized : FrameStatus::kTracked;
  f.ref_keyframe = last_keyframe_;
  if (current > last_tracked_) {
    prev_tracked_ = last_tracked_;
    last_tracked_ = current;
    MaybeAddKeyframe(current);
  }
  return true;
}

bool VisualOdometry::Relocalize(int current) {
  if (last_tracked_ < 0) return false;
  const Eigen::Vector3d centre = frames_[last_tracked_].cam_from_world.Inverse().translation;
  std::vector<std::pair<double, int>> by_distance;
  for (const Keyframe& kf : map_.keyframes()) {
    if (Root(kf.segment) == Root(segment_))
      by_distance.push_back({(kf.Centre() - centre).norm(), kf.id});
  }
  std::sort(by_distance.begin(), by_distance.end());
  for (size_t i = 0; i < std::min<size_t>(6, by_distance.size()); ++i) {
    const Localization loc =
        LocalizeAgainstKeyframe(map_, by_distance[i].second, frames_[current].features, camera_,
                                options_.min_tracked, options_.relocalization);
    if (loc.ok && TrackFrom(current, loc.cam_from_world, true)) {
      ++stats_.relocalizations;
      return true;
    }
  }
  return false;
}

void VisualOdometry::MaybeAddKeyframe(int current) {
  FrameData& f = frames_[current];
  const Keyframe& last = map_.keyframes()[last_keyframe_];
  const double baseline = (f.cam_from_world.Inverse().translation - last.Centre()).norm();
  const double rotation_deg =
      RotationAngleRad(f.cam_from_world.rotation, last.cam_from_world.rotation) * 180.0 / M_PI;
  const int tracked = static_cast<int>(frame_matches_[current].size());
  const bool need = baseline > options_.keyframe_baseline * scene_depth_ ||
                    rotation_deg > options_.keyframe_rotation_deg ||
                    tracked < options_.keyframe_track_ratio * last_keyframe_tracked_;
  if (!need) return;
  const auto start = std::chrono::steady_clock::now();
  const int kf = map_.AddKeyframe(f.index, f.cam_from_world, f.features, segment_).id;
  f.keyframe = kf;
  for (const auto& [point, kp] : frame_matches_[current]) map_.AddObservation(point, kf, kp);
  std::vector<int> neighbours;
  for (int k = kf - 1;
       k >= 0 && static_cast<int>(neighbours.size()) < options_.triangulation_neighbours; --k) {
    if (RootOf(k) == RootOf(kf)) neighbours.push_back(k);
  }
  TriangulateNewPoints(map_, kf, neighbours, camera_, options_.mapping);
  FusePoints(map_, kf, PointsOf(LocalKeyframes(f.cam_from_world.Inverse().translation)), camera_,
             options_.mapping.fuse);
  PlaceRecognition(kf);
  NoteLoop(kf);
  Adjust(Free(kf - options_.local_window + 1, kf), options_.local_ba_iterations);
  CullPoints(map_, kf, options_.mapping);
  if (options_.refine_lens && !lens_refined_ && kf + 1 >= options_.lens_keyframes) {
    RefineLens(options_.global_ba_iterations);
    lens_refined_ = true;
  }
  scene_depth_ = MedianDepth(map_, kf);
  last_keyframe_ = kf;
  last_keyframe_tracked_ = 0;
  for (int id : map_.keyframes()[kf].point_of) last_keyframe_tracked_ += id >= 0;
  f.cam_from_world = map_.keyframes()[kf].cam_from_world;
  stats_.mapping_wall_s += Seconds(start);
}

void VisualOdometry::PlaceRecognition(int kf) {
  const Keyframe& k = map_.keyframes()[kf];
  const int root = RootOf(kf);
  // Another map near where this one put the keyframe (a new map starts where
  // the old one's motion predicts: near, not on, its ground) ...
  int other = -1;
  double other_d = kMergeReach * options_.near_radius * scene_depth_;
  // ... or an earlier pass of this map: close in space but far in time.
  int best = -1;
  double best_d = options_.near_radius * scene_depth_;
  for (const Keyframe& old : map_.keyframes()) {
    if (old.id >= kf) break;
    const double d = (old.Centre() - k.Centre()).norm();
    if (Root(old.segment) != root) {
      if (d < other_d) {
        other_d = d;
        other = old.id;
      }
    } else if (old.id <= kf - 3 * options_.recent_keyframes && d < best_d) {
      best_d = d;
      best = old.id;
    }
  }
  if (other >= 0) {
    const Localization loc =
        LocalizeAgainstKeyframe(map_, other, k.features, camera_,
                                options_.place_recognition_min_inliers, options_.relocalization);
    if (loc.ok && MergeMaps(kf, other, loc)) return;
  }
  if (best < 0) return;
  // Already joined (the projection search found the old points): nothing to do.
  int shared = 0;
  for (int id : k.point_of) {
    if (id < 0) continue;
    for (const Observation& o : map_.points()[id].observations) shared += o.keyframe == best;
  }
  if (shared > options_.place_recognition_min_inliers) return;
  const Localization loc =
      LocalizeAgainstKeyframe(map_, best, k.features, camera_,
                              options_.place_recognition_min_inliers, options_.relocalization);
  if (!loc.ok) return;
  for (const ProjectedMatch& m : loc.inliers) {
    const int existing = map_.keyframes()[kf].point_of[m.keypoint];
    if (existing < 0) {
      map_.AddObservation(m.point, kf, m.keypoint);
    } else if (existing != m.point) {
      map_.Merge(existing, m.point);
    }
  }
  ++stats_.place_recognitions;
  // A large correction closes a loop: spread over the keyframes since the
  // place was last seen, then the whole map adjusted.
  const double jump = (loc.cam_from_world.Inverse().translation - k.Centre()).norm();
  if (jump > 0.03 * scene_depth_) {
    const auto start = std::chrono::steady_clock::now();
    SpreadLoopCorrection(kf, best, loc);
    Adjust(Free(0, kf), options_.global_ba_iterations / 2);
    stats_.global_ba_wall_s += Seconds(start);
    MapJoin join;
    join.kind = "loop";
    join.frame = k.frame;
    join.with_frame = map_.keyframes()[best].frame;
    join.frames_before = join.with_frame - frames_.front().index + 1;
    join.frames_after = join.frame - join.with_frame;
    join.correction = jump;
    join.seconds = Seconds(start);
    stats_.joins.push_back(join);
    ++stats_.loops_closed;
    in_loop_ = true;
  }
}

void VisualOdometry::NoteLoop(int kf) {
  // Points of keyframes made long before (an earlier pass, lane or plate)
  // seen again: the map closes on itself here.
  int old_points = 0, oldest = kf;
  for (int id : map_.keyframes()[kf].point_of) {
    if (id < 0 || map_.points()[id].bad) continue;
    int first = kf;
    for (const Observation& o : map_.points()[id].observations) first = std::min(first, o.keyframe);
    if (first <= kf - 3 * options_.recent_keyframes && RootOf(first) == RootOf(kf)) {
      ++old_points;
      oldest = std::min(oldest, first);
    }
  }
  const bool closing = old_points >= options_.place_recognition_min_inliers;
  if (closing && !in_loop_) {
    MapJoin join;
    join.kind = "loop";
    join.frame = map_.keyframes()[kf].frame;
    join.with_frame = map_.keyframes()[oldest].frame;
    join.frames_before = join.with_frame - frames_.front().index + 1;
    join.frames_after = join.frame - join.with_frame;
    stats_.joins.push_back(join);
    ++stats_.loops_closed;
  }
  in_loop_ = closing;
}

void VisualOdometry::SpreadLoopCorrection(int kf, int old_kf, const Localization& loc) {
  // The similarity that takes keyframe kf's points to where the old keyframe's
  // map has them; keyframe k after the old one takes the share
  // (k - old_kf) / (kf - old_kf) of it (rotation by slerp, translation and
  // log scale linearly), each point its first keyframe's.
  std::vector<Eigen::Vector3d> mine, theirs;
  const Keyframe& k = map_.keyframes()[kf];
  for (const ProjectedMatch& m : loc.inliers) {
    const int id = k.point_of[m.keypoint];
    if (id < 0 || id == m.point || map_.points()[id].bad || map_.points()[m.point].bad) continue;
    mine.push_back(map_.points()[id].xyz);
    theirs.push_back(map_.points()[m.point].xyz);
  }
  std::optional<Sim3d> s;
  if (static_cast<int>(mine.size()) >= options_.merge_min_points)
    s = AlignUmeyamaRansac(mine, theirs, 0.02 * scene_depth_);
  if (!s) return;
  const auto share = [&](int key) {
    return std::clamp(static_cast<double>(key - old_kf) / std::max(1, kf - old_kf), 0.0, 1.0);
  };
  const auto partial = [&](double w) {
    Sim3d p;
    p.scale = std::exp(w * std::log(s->scale));
    p.rigid = Rigid3d(Eigen::Quaterniond::Identity().slerp(w, s->rigid.rotation),
                      w * s->rigid.translation);
    return p;
  };
  const int root = RootOf(kf);
  std::vector<char> moved(map_.points().size(), 0);
  for (MapPoint& p : map_.points()) {
    if (p.bad || RootOf(p.first_keyframe) != root || p.first_keyframe <= old_kf) continue;
    p.xyz = partial(share(p.first_keyframe)) * p.xyz;
  }
  for (Keyframe& key : map_.keyframes()) {
    if (key.id <= old_kf || Root(key.segment) != root) continue;
    const Sim3d c = partial(share(key.id));
    const Eigen::Quaterniond q = key.cam_from_world.rotation * c.rigid.rotation.conjugate();
    key.cam_from_world =
        Rigid3d(q, c.scale * key.cam_from_world.translation - (q * c.rigid.translation));
  }
  for (FrameData& f : frames_) {
    if (f.keyframe >= 0) f.cam_from_world = map_.keyframes()[f.keyframe].cam_from_world;
  }
}

bool VisualOdometry::MergeMaps(int kf, int old_kf, const Localization& loc) {
  const auto start = std::chrono::steady_clock::now();
  const int from = RootOf(kf), into = RootOf(old_kf);
  // The keyframe's keypoints that see a point of each map: the same place in both.
  std::vector<Eigen::Vector3d> in_from, in_into;
  std::vector<std::pair<int, int>> pairs;  // (point of `from`, point of `into`)
  const Keyframe& k = map_.keyframes()[kf];
  for (const ProjectedMatch& m : loc.inliers) {
    const int mine = k.point_of[m.keypoint];
    if (mine < 0 || map_.points()[mine].bad || map_.points()[m.point].bad) continue;
    in_from.push_back(map_.points()[mine].xyz);
    in_into.push_back(map_.points()[m.point].xyz);
    pairs.push_back({mine, m.point});
  }
  if (static_cast<int>(pairs.size()) < options_.merge_min_points) return false;
  // from -> into: x_into = s R x_from + t, robust to a wrong pair.
  const std::optional<Sim3d> found = AlignUmeyamaRansac(in_from, in_into, 0.02 * scene_depth_);
  if (!found) return false;
  const double scale = found->scale;
  const Eigen::Quaterniond& rotation = found->rigid.rotation;
  const Eigen::Vector3d& shift = found->rigid.translation;
  for (Keyframe& key : map_.keyframes()) {
    if (Root(key.segment) != from) continue;
    // X_c = R_c X_from + t_c, X_from = (R^T (X_into - t)) / s: scaled by s,
    // cam_from_into = (R_c R^T, s t_c - R_c R^T t).
    const Eigen::Quaterniond q = key.cam_from_world.rotation * rotation.conjugate();
    key.cam_from_world = Rigid3d(q, scale * key.cam_from_world.translation - (q * shift));
  }
  for (FrameData& f : frames_) {
    const bool in_from = f.keyframe >= 0 ? RootOf(f.keyframe) == from
                                         : (f.ref_keyframe >= 0 && RootOf(f.ref_keyframe) == from);
    if (!in_from || f.status == FrameStatus::kLost || f.status == FrameStatus::kNotInitialized)
      continue;
    if (f.keyframe >= 0) {
      f.cam_from_world = map_.keyframes()[f.keyframe].cam_from_world;
    } else {
      const Eigen::Quaterniond q = f.cam_from_world.rotation * rotation.conjugate();
      f.cam_from_world = Rigid3d(q, scale * f.cam_from_world.translation - (q * shift));
    }
  }
  std::vector<char> moved(map_.points().size(), 0);
  for (const Keyframe& key : map_.keyframes()) {
    if (Root(key.segment) != from) continue;
    for (int id : key.point_of) {
      if (id < 0 || moved[id]) continue;
      moved[id] = 1;
      map_.points()[id].xyz = *found * map_.points()[id].xyz;
    }
  }
  for (const auto& [mine, theirs] : pairs) map_.Merge(mine, theirs);
  for (const ProjectedMatch& m : loc.inliers) {
    if (map_.keyframes()[kf].point_of[m.keypoint] < 0) map_.AddObservation(m.point, kf, m.keypoint);
  }
  // One map: the older one's gauge holds it; the newer one's scale is the older's.
  segment_parent_[from] = into;
  scene_depth_ *= scale;
  Adjust(Free(0, static_cast<int>(map_.keyframes().size()) - 1), options_.global_ba_iterations);
  ++stats_.maps_merged;
  MapJoin join;
  join.kind = "merge";
  join.frame = k.frame;
  join.with_frame = map_.keyframes()[old_kf].frame;
  for (const FrameData& f : frames_) {
    const int ref = f.keyframe >= 0 ? f.keyframe : f.ref_keyframe;
    if (ref < 0 || f.status == FrameStatus::kLost) continue;
    if (map_.keyframes()[ref].segment == from)
      ++join.frames_after;
    else if (Root(map_.keyframes()[ref].segment) == into)
      ++join.frames_before;
  }
  join.correction =
      (loc.cam_from_world.Inverse().translation - map_.keyframes()[kf].Centre()).norm();
  join.scale = scale;
  join.seconds = Seconds(start);
  stats_.joins.push_back(join);
  return true;
}

void VisualOdometry::RefineLens(int max_iterations) {
  const auto start = std::chrono::steady_clock::now();
  const int last = static_cast<int>(map_.keyframes().size()) - 1;
  for (int round = 0; round < options_.lens_rounds; ++round) {
    const DomeCurvature dome = MeasureDome(map_);
    if (round == 0 && stats_.lens_refinements == 0) stats_.dome_before = dome.a;
    stats_.dome_after = dome.a;
    // Too few views to say, the dome within its own noise, or none left to
    // speak of (0.1 px at the image's edge for the shipped lens).
    if (dome.keyframes < kLensMinKeyframes || std::abs(dome.a) < kLensSigmas * dome.a_se ||
        std::abs(dome.a) < 1e-4)
      break;
    camera_.k1 -= dome.a;
    UndistortAll();
    Adjust(Free(0, last), max_iterations);
    ++stats_.lens_refinements;
  }
  stats_.k1_refined = camera_.k1;
  stats_.k2_refined = camera_.k2;
  stats_.lens_wall_s += Seconds(start);
}

void VisualOdometry::UndistortAll() {
  for (FrameData& f : frames_) {
    Undistort(f.features, camera_, f.motion);
    if (f.keyframe >= 0) map_.keyframes()[f.keyframe].features.normalized = f.features.normalized;
  }
}

void VisualOdometry::ReestimateMotion() {
  if (camera_.rolling_shutter_s <= 0.0) return;
  for (FrameData& f : frames_) {
    if (f.keyframe >= 0) f.cam_from_world = map_.keyframes()[f.keyframe].cam_from_world;
  }
  const auto posed = [&](int i) {
    return i >= 0 && i < static_cast<int>(frames_.size()) &&
           (frames_[i].status == FrameStatus::kTracked ||
            frames_[i].status == FrameStatus::kRelocalized);
  };
  std::vector<FrameMotion> motion(frames_.size());
  for (int i = 0; i < static_cast<int>(frames_.size()); ++i) {
    if (!posed(i)) continue;
    // Neighbours in the same map (a frame across a new map's start is not one).
    const auto root = [&](int j) {
      const int own = frames_[j].keyframe >= 0 ? frames_[j].keyframe : frames_[j].ref_keyframe;
      return own >= 0 ? RootOf(own) : -1;
    };
    const int a = posed(i - 1) && root(i - 1) == root(i) ? i - 1 : i;
    const int b = posed(i + 1) && root(i + 1) == root(i) ? i + 1 : i;
    if (a == b) continue;
    const Keyframe* near =
        frames_[i].keyframe >= 0 ? &map_.keyframes()[frames_[i].keyframe] : nullptr;
    const double depth = near ? MedianDepth(map_, near->id) : scene_depth_;
    // The motion from a to b, seen in frame i's camera frame (a and b are
    // at most a frame from it: their rotations differ by a degree or so).
    motion[i] = MotionBetween(frames_[a].cam_from_world, frames_[b].cam_from_world,
                              frames_[b].t_s - frames_[a].t_s, depth);
  }
  for (size_t i = 0; i < frames_.size(); ++i) frames_[i].motion = motion[i];
  UndistortAll();
}

void VisualOdometry::Adjust(const std::set<int>& free, int max_iterations) {
  BundleAdjustmentOptions ba = options_.bundle_adjustment;
  ba.max_iterations = max_iterations;
  std::vector<Rigid3d> before;
  for (const Keyframe& kf : map_.keyframes()) before.push_back(kf.cam_from_world);
  const BundleAdjustmentSummary summary = BundleAdjust(map_, camera_, free, ba);
  // The frames tracked after a keyframe that moved move with it: their pose
  // relative to it stays (T_f_w' = T_f_w T_kf_w^-1 T_kf_w').
  for (FrameData& f : frames_) {
    if (f.keyframe >= 0 || f.ref_keyframe < 0 || !free.count(f.ref_keyframe)) continue;
    if (f.status != FrameStatus::kTracked && f.status != FrameStatus::kRelocalized) continue;
    f.cam_from_world = f.cam_from_world * before[f.ref_keyframe].Inverse() *
                       map_.keyframes()[f.ref_keyframe].cam_from_world;
  }
  ++stats_.ba_solves;
  stats_.ba_outliers_removed += summary.outliers_removed;
  stats_.ba_wall_s += summary.seconds;
}

void VisualOdometry::AdjustAll() {
  if (map_.keyframes().size() < 2) return;
  const auto start = std::chrono::steady_clock::now();
  Adjust(Free(0, static_cast<int>(map_.keyframes().size()) - 1), options_.global_ba_iterations);
  stats_.global_ba_wall_s += Seconds(start);
}

void VisualOdometry::RelocalizeAtEnd(FrameData& f) {
  // Nearest keyframes in time, tried in turn.
  std::vector<std::pair<int, int>> by_gap;
  for (const Keyframe& kf : map_.keyframes())
    by_gap.push_back({std::abs(kf.frame - f.index), kf.id});
  std::sort(by_gap.begin(), by_gap.end());
  for (size_t c = 0; c < std::min<size_t>(4, by_gap.size()); ++c) {
    const Localization loc = LocalizeAgainstKeyframe(map_, by_gap[c].second, f.features, camera_,
                                                     options_.min_tracked, options_.relocalization);
    if (!loc.ok) continue;
    int inliers = 0;
    f.ref_keyframe = by_gap[c].second;
    Refine(f, loc.cam_from_world, &inliers);
    if (inliers >= options_.min_tracked) {
      f.status = FrameStatus::kRelocalized;
      ++stats_.relocalizations;
      return;
    }
    f.ref_keyframe = -1;
  }
}

void VisualOdometry::LocalizeAllAtEnd() {
  if (map_.keyframes().empty()) return;
  for (FrameData& f : frames_) {
    if (f.keyframe >= 0) f.cam_from_world = map_.keyframes()[f.keyframe].cam_from_world;
    if (f.status == FrameStatus::kTracked || f.status == FrameStatus::kRelocalized) {
      int inliers = 0;
      const Rigid3d tracked = f.cam_from_world;
      Refine(f, tracked, &inliers);
      if (inliers < options_.min_tracked) f.cam_from_world = tracked;
    } else {
      RelocalizeAtEnd(f);
    }
  }
}

Rigid3d VisualOdometry::FirstPose() const {
  for (const FrameData& f : frames_) {
    if (f.status == FrameStatus::kTracked || f.status == FrameStatus::kRelocalized)
      return f.cam_from_world;
  }
  return Rigid3d();
}

void VisualOdometry::AddFrameResults(const Rigid3d& old_from_world, VoResult& result) {
  // The final maps (roots of merged segments), numbered by their first frame.
  std::vector<int> map_of_root(segment_parent_.size(), -1);
  int lost_from = -1;
  for (size_t i = 0; i < frames_.size(); ++i) {
    const FrameData& f = frames_[i];
    FrameResult r;
    r.index = f.index;
    r.t_s = f.t_s;
    r.status = f.status;
    r.keyframe = f.keyframe >= 0;
    if (r.has_pose()) {
      const int own = f.keyframe >= 0 ? f.keyframe : f.ref_keyframe;
      const int root = own >= 0 ? RootOf(own) : Root(segment_);
      if (map_of_root[root] < 0) {
        map_of_root[root] = static_cast<int>(stats_.map_frames.size());
        stats_.map_frames.push_back(0);
      }
      r.map = map_of_root[root];
      ++stats_.map_frames[r.map];
      r.cam_from_world = f.cam_from_world * old_from_world;
      for (const auto& [point, kp] : frame_matches_[i]) {
        if (!map_.points()[point].bad)
          r.observations.push_back({point, f.features.normalized[kp], f.features.SigmaPx(kp)});
      }
      ++stats_.tracked;
      if (lost_from >= 0) stats_.lost_spans.push_back({lost_from, static_cast<int>(i) - 1});
      lost_from = -1;
    } else if (lost_from < 0) {
      lost_from = static_cast<int>(i);
    }
    result.frames.push_back(std::move(r));
  }
  if (lost_from >= 0)
    stats_.lost_spans.push_back({lost_from, static_cast<int>(frames_.size()) - 1});
}

VoResult VisualOdometry::Finish() {
  const auto start = std::chrono::steady_clock::now();
  VoResult result;
  result.camera = camera_;
  // The rolling shutter's correction from the poses on both sides of each
  // frame, the map adjusted to it, and only then the lens's dome: an
  // uncorrected shutter bends the deck too.
  if (camera_.rolling_shutter_s > 0.0 && map_.keyframes().size() >= 2) {
    ReestimateMotion();
    AdjustAll();
  }
  if (options_.refine_lens && map_.keyframes().size() >= 10)
    RefineLens(options_.global_ba_iterations);
  ReestimateMotion();
  AdjustAll();
  LocalizeAllAtEnd();
  // World frame = the first camera with a pose (the first frame unless it was lost).
  const Rigid3d world_from_old = FirstPose();  // maps the map's frame to the first camera's
  const Rigid3d old_from_world = world_from_old.Inverse();
  result.points.assign(map_.points().size(),
                       Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  for (const MapPoint& p : map_.points()) {
    if (!p.bad) result.points[p.id] = world_from_old * p.xyz;
  }
  AddFrameResults(old_from_world, result);
  stats_.frames = static_cast<int>(frames_.size());
  stats_.keyframes = static_cast<int>(map_.keyframes().size());
  stats_.points = map_.GoodPoints();
  stats_.wall_s =
      stats_.extract_wall_s + stats_.track_wall_s + stats_.mapping_wall_s + Seconds(start);
  result.stats = stats_;
  return result;
}

}  // namespace trisense::core
