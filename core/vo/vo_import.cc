#include "core/vo/vo_import.h"

#include <cmath>
#include <limits>
#include <map>

#include "core/io/csv.h"
#include "core/io/tum.h"

namespace trisense::core {

namespace fs = std::filesystem;

Expected<VoResult> ImportVisualOdometry(const fs::path& folder, const CameraModel& camera,
                                        const std::vector<FrameRecord>& frames) {
  Expected<std::vector<StampedPose>> trajectory = ReadTum(folder / "trajectory.tum");
  if (!trajectory.ok()) return trajectory.status();
  if (trajectory->empty())
    return Status::Error((folder / "trajectory.tum").string() + ": no poses");
  VoResult result;
  result.camera = camera;
  result.frames.resize(frames.size());
  size_t next = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    FrameResult& f = result.frames[i];
    f.index = frames[i].index;
    f.t_s = frames[i].t_s;
    f.status = FrameStatus::kLost;
    while (next < trajectory->size() && (*trajectory)[next].t_s < frames[i].t_s - 1e-3) ++next;
    if (next < trajectory->size() && std::abs((*trajectory)[next].t_s - frames[i].t_s) <= 1e-3) {
      f.status = FrameStatus::kTracked;
      f.cam_from_world = (*trajectory)[next].world_from_sensor.Inverse();
    }
  }
  if (fs::exists(folder / "points.csv")) {
    Expected<CsvTable> points = CsvTable::Read(folder / "points.csv", {"id", "x", "y", "z"});
    if (!points.ok()) return points.status();
    std::map<long long, int> slot;
    for (size_t r = 0; r < points->rows(); ++r) {
      Expected<long long> id = points->Integer(r, "id");
      if (!id.ok()) return id.status();
      Eigen::Vector3d x;
      for (int k = 0; k < 3; ++k) {
        Expected<double> v = points->Double(r, std::string(1, "xyz"[k]));
        if (!v.ok()) return v.status();
        x[k] = *v;
      }
      slot[*id] = static_cast<int>(result.points.size());
      result.points.push_back(x);
    }
    if (fs::exists(folder / "observations.csv")) {
      Expected<CsvTable> obs =
          CsvTable::Read(folder / "observations.csv", {"frame", "point", "u_px", "v_px"});
      if (!obs.ok()) return obs.status();
      for (size_t r = 0; r < obs->rows(); ++r) {
        Expected<long long> frame = obs->Integer(r, "frame");
        Expected<long long> point = obs->Integer(r, "point");
        Expected<double> u = obs->Double(r, "u_px");
        Expected<double> v = obs->Double(r, "v_px");
        if (!frame.ok()) return frame.status();
        if (!point.ok()) return point.status();
        if (!u.ok()) return u.status();
        if (!v.ok()) return v.status();
        if (*frame < 0 || *frame >= static_cast<long long>(frames.size()) || !slot.count(*point)) {
          return Status::Error((folder / "observations.csv").string() + ":" +
                               std::to_string(r + 2) +
                               ": frame or point not in the trajectory or points.csv");
        }
        result.frames[*frame].observations.push_back(
            {slot[*point], camera.PixelToNormalized({*u, *v}), 1.0});
      }
    }
  }
  // Frames before the first pose: not initialised (a late start); frames
  // without a pose after it: lost, in spans, as trisense's own VO reports them.
  bool started = false;
  for (size_t i = 0; i < result.frames.size(); ++i) {
    FrameResult& f = result.frames[i];
    started = started || f.has_pose();
    if (f.has_pose()) continue;
    if (!started) {
      f.status = FrameStatus::kNotInitialized;
      continue;
    }
    const int k = static_cast<int>(i);
    auto& spans = result.stats.lost_spans;
    if (!spans.empty() && spans.back().second == k - 1)
      spans.back().second = k;
    else
      spans.push_back({k, k});
  }
  // A span running to the end is lost too (the system stopped).
  for (const FrameResult& f : result.frames) result.stats.tracked += f.has_pose();
  result.stats.frames = static_cast<int>(frames.size());
  result.stats.points = static_cast<int>(result.points.size());
  return result;
}

}  // namespace trisense::core
