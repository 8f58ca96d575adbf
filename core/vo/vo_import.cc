#include "core/vo/vo_import.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "core/io/csv.h"
#include "core/io/stella_map.h"
#include "core/io/tum.h"

namespace trisense::core {

namespace fs = std::filesystem;

namespace {

// The trajectory file of the formats recognised, in order of preference.
struct Format {
  const char* trajectory;
  const char* system;
};
constexpr Format kFormats[] = {
    {"trajectory.tum", "trisense"},
    {"CameraTrajectory.txt", "ORB-SLAM3"},
    {"KeyFrameTrajectory.txt", "ORB-SLAM3 (keyframes)"},
    {"frame_trajectory.txt", "stella_vslam"},
    {"keyframe_trajectory.txt", "stella_vslam (keyframes)"},
};

// A stella_vslam map database in the folder: map.db, or the only *.db.
std::optional<fs::path> StellaDatabase(const fs::path& folder) {
  if (fs::exists(folder / "map.db")) return folder / "map.db";
  std::optional<fs::path> found;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    if (e.path().extension() != ".db") continue;
    if (found) return std::nullopt;
    found = e.path();
  }
  return found;
}

// The frame of frames.csv stamped `t_s` (within 1 ms), or -1.
int FrameAt(const std::vector<FrameRecord>& frames, double t_s) {
  const auto it = std::lower_bound(frames.begin(), frames.end(), t_s - 1e-3,
                                   [](const FrameRecord& f, double t) { return f.t_s < t; });
  return it != frames.end() && std::abs(it->t_s - t_s) <= 1e-3
             ? static_cast<int>(it - frames.begin())
             : -1;
}

// stella_vslam's map: its landmarks as points, each keyframe's keypoints
// that see one as observations (undistorted pixels, normalised with calib.yaml).
Status AddStellaMap(const fs::path& db, const CameraModel& camera,
                    const std::vector<FrameRecord>& frames, VoResult* result) {
  Expected<StellaMap> map = ReadStellaMap(db);
  if (!map.ok()) return map.status();
  std::map<long long, int> slot;
  for (const StellaLandmark& l : map->landmarks) {
    slot[l.id] = static_cast<int>(result->points.size());
    result->points.push_back(l.xyz);
  }
  for (const StellaKeyframe& k : map->keyframes) {
    const int f = FrameAt(frames, k.t_s);
    if (f < 0)
      return Status::Error(db.string() + ": keyframe " + std::to_string(k.id) + " (ts " +
                           FormatDouble(k.t_s) + " s) matches no frame of frames.csv");
    FrameResult& frame = result->frames[f];
    if (!frame.has_pose()) {  // a keyframe the trajectory file left out
      frame.status = FrameStatus::kTracked;
      frame.cam_from_world = k.cam_from_world;
    }
    frame.keyframe = true;
    for (size_t i = 0; i < k.keypoints_px.size(); ++i) {
      const auto p = slot.find(k.landmark[i]);
      if (k.landmark[i] < 0 || p == slot.end()) continue;
      const Eigen::Vector2d& px = k.keypoints_px[i];
      frame.observations.push_back(
          {p->second,
           Eigen::Vector2d((px.x() - camera.cx) / camera.fx, (px.y() - camera.cy) / camera.fy),
           1.0});
    }
  }
  return Status::Ok();
}

// Each frame's pose from the trajectory: a pose stamped within 1 ms of the
// frame, or lost.
std::vector<FrameResult> FramesOnTrajectory(const std::vector<StampedPose>& trajectory,
                                            const std::vector<FrameRecord>& frames) {
  std::vector<FrameResult> out(frames.size());
  size_t next = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    FrameResult& f = out[i];
    f.index = frames[i].index;
    f.t_s = frames[i].t_s;
    f.status = FrameStatus::kLost;
    while (next < trajectory.size() && trajectory[next].t_s < frames[i].t_s - 1e-3) ++next;
    if (next < trajectory.size() && std::abs(trajectory[next].t_s - frames[i].t_s) <= 1e-3) {
      f.status = FrameStatus::kTracked;
      f.cam_from_world = trajectory[next].world_from_sensor.Inverse();
    }
  }
  return out;
}

// points.csv into result.points; `slot` maps its ids to their index there.
Status ReadPoints(const fs::path& file, VoResult* result, std::map<long long, int>* slot) {
  Expected<CsvTable> points = CsvTable::Read(file, {"id", "x", "y", "z"});
  if (!points.ok()) return points.status();
  for (size_t r = 0; r < points->rows(); ++r) {
    Expected<long long> id = points->Integer(r, "id");
    if (!id.ok()) return id.status();
    Eigen::Vector3d x;
    for (int k = 0; k < 3; ++k) {
      Expected<double> v = points->Double(r, std::string(1, "xyz"[k]));
      if (!v.ok()) return v.status();
      x[k] = *v;
    }
    (*slot)[*id] = static_cast<int>(result->points.size());
    result->points.push_back(x);
  }
  return Status::Ok();
}

// observations.csv onto the frames, in the points' slots.
Status ReadObservations(const fs::path& file, const CameraModel& camera,
                        const std::map<long long, int>& slot, VoResult* result) {
  Expected<CsvTable> obs = CsvTable::Read(file, {"frame", "point", "u_px", "v_px"});
  if (!obs.ok()) return obs.status();
  const long long frames = static_cast<long long>(result->frames.size());
  for (size_t r = 0; r < obs->rows(); ++r) {
    Expected<long long> frame = obs->Integer(r, "frame");
    Expected<long long> point = obs->Integer(r, "point");
    Expected<double> u = obs->Double(r, "u_px");
    Expected<double> v = obs->Double(r, "v_px");
    if (!frame.ok()) return frame.status();
    if (!point.ok()) return point.status();
    if (!u.ok()) return u.status();
    if (!v.ok()) return v.status();
    if (*frame < 0 || *frame >= frames || !slot.count(*point)) {
      return Status::Error(file.string() + ":" + std::to_string(r + 2) +
                           ": frame or point not in the trajectory or points.csv");
    }
    result->frames[*frame].observations.push_back(
        {slot.at(*point), camera.PixelToNormalized({*u, *v}), 1.0});
  }
  return Status::Ok();
}

// Frames before the first pose: not initialised (a late start); frames
// without a pose after it: lost, in spans, as trisense's own VO reports them
// (a span running to the end is lost too: the system stopped).
void CountLostSpans(VoResult* result) {
  bool started = false;
  for (size_t i = 0; i < result->frames.size(); ++i) {
    FrameResult& f = result->frames[i];
    started = started || f.has_pose();
    if (f.has_pose()) continue;
    if (!started) {
      f.status = FrameStatus::kNotInitialized;
      continue;
    }
    const int k = static_cast<int>(i);
    auto& spans = result->stats.lost_spans;
    if (!spans.empty() && spans.back().second == k - 1)
      spans.back().second = k;
    else
      spans.push_back({k, k});
  }
}

}  // namespace

Expected<VoResult> ImportVisualOdometry(const fs::path& folder, const CameraModel& camera,
                                        const std::vector<FrameRecord>& frames) {
  if (!fs::is_directory(folder)) return Status::Error(folder.string() + ": no such folder");
  const Format* format = nullptr;
  for (const Format& f : kFormats) {
    if (!format && fs::exists(folder / f.trajectory)) format = &f;
  }
  if (!format)
    return Status::Error(folder.string() +
                         ": no trajectory (trajectory.tum, ORB-SLAM3's CameraTrajectory.txt or "
                         "KeyFrameTrajectory.txt, stella_vslam's frame_trajectory.txt or "
                         "keyframe_trajectory.txt)");
  Expected<std::vector<StampedPose>> trajectory = ReadTum(folder / format->trajectory);
  if (!trajectory.ok()) return trajectory.status();
  if (trajectory->empty())
    return Status::Error((folder / format->trajectory).string() + ": no poses");
  VoResult result;
  result.camera = camera;
  result.system = format->system;
  result.frames = FramesOnTrajectory(*trajectory, frames);
  if (std::string(format->system).rfind("stella", 0) == 0) {
    if (const std::optional<fs::path> db = StellaDatabase(folder))
      TS_RETURN_IF_ERROR(AddStellaMap(*db, camera, frames, &result));
  }
  if (fs::exists(folder / "points.csv")) {
    std::map<long long, int> slot;
    TS_RETURN_IF_ERROR(ReadPoints(folder / "points.csv", &result, &slot));
    if (fs::exists(folder / "observations.csv"))
      TS_RETURN_IF_ERROR(ReadObservations(folder / "observations.csv", camera, slot, &result));
  }
  CountLostSpans(&result);
  for (const FrameResult& f : result.frames) result.stats.tracked += f.has_pose();
  result.stats.frames = static_cast<int>(frames.size());
  result.stats.points = static_cast<int>(result.points.size());
  return result;
}

}  // namespace trisense::core
