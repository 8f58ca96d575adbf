#include "core/io/tum.h"

#include <cmath>
#include <sstream>

#include "core/io/csv.h"
#include "core/io/file_util.h"

namespace trisense::core {

std::string FormatTum(const std::vector<StampedPose>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  for (const StampedPose& p : poses) {
    const Eigen::Vector3d& t = p.world_from_sensor.translation;
    const Eigen::Quaterniond& q = p.world_from_sensor.rotation;
    for (double v : {p.t_s, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
      out += FormatDouble(v) + ' ';
    }
    out.back() = '\n';
  }
  return out;
}

Status WriteTum(const std::filesystem::path& path, const std::vector<StampedPose>& poses) {
  return WriteTextFile(path, FormatTum(poses));
}

Expected<std::vector<StampedPose>> ReadTum(const std::filesystem::path& path) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  return ParseTum(*text, path);
}

Expected<std::vector<StampedPose>> ParseTum(const std::string& text,
                                            const std::filesystem::path& path) {
  std::vector<StampedPose> poses;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double v[8];
    for (double& x : v) {
      if (!(fields >> x)) {
        return Status::Error(path.string() + ":" + std::to_string(line_no) +
                             ": expected 8 numbers 't tx ty tz qx qy qz qw'");
      }
    }
    for (double x : v) {
      if (!std::isfinite(x))
        return Status::Error(path.string() + ":" + std::to_string(line_no) +
                             ": not a finite number");
    }
    if (!poses.empty() && v[0] <= poses.back().t_s)
      return Status::Error(path.string() + ":" + std::to_string(line_no) +
                           ": timestamps must increase");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) {
      return Status::Error(path.string() + ":" + std::to_string(line_no) +
                           ": quaternion is not unit");
    }
    poses.push_back({v[0], Rigid3d(q, Eigen::Vector3d(v[1], v[2], v[3]))});
  }
  return poses;
}

}  // namespace trisense::core
