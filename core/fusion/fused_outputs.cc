#include "core/fusion/fused_outputs.h"

#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"

namespace trisense::core {

Status WriteCameraTrajectory(const std::filesystem::path& path, const CameraTrack& track) {
  std::vector<StampedPose> poses;
  for (size_t k = 0; k < track.cam_from_world.size(); ++k)
    poses.push_back({track.t_s[k], track.cam_from_world[k].Inverse()});
  return WriteTum(path, poses);
}

Status WriteGprScans(const std::filesystem::path& path, const std::vector<GeorefScan>& scans) {
  CsvWriter csv({"j", "l_m", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw"});
  for (const GeorefScan& s : scans) {
    const Eigen::Vector3d& t = s.world_from_gpr.translation;
    const Eigen::Quaterniond& q = s.world_from_gpr.rotation;
    csv.Add(s.j).Add(s.l_m).Add(t.x()).Add(t.y()).Add(t.z()).Add(q.x()).Add(q.y()).Add(q.z()).Add(
        q.w());
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

Status WriteTssms(const std::filesystem::path& path, const std::vector<Tssm>& tssms,
                  const CameraTrack& track) {
  CsvWriter csv({"p", "scan", "l_m", "frame", "alpha", "plate", "edge", "entering", "t_s",
                 "cam_x_m", "cam_y_m", "cam_z_m", "cam_qx", "cam_qy", "cam_qz", "cam_qw", "gpr_x_m",
                 "gpr_y_m", "gpr_z_m"});
  for (const Tssm& t : tssms) {
    const Crossing& c = t.crossing;
    const Rigid3d world_from_cam = c.cam_from_world.Inverse();
    csv.Add(t.p)
        .Add(t.scan)
        .Add(t.l_m)
        .Add(track.frame[c.k])
        .Add(c.alpha)
        .Add(c.plate)
        .Add(c.plate * 4 + c.side);
    csv.Add(c.entering ? 1 : 0).Add(c.t_s);
    csv.Add(world_from_cam.translation.x())
        .Add(world_from_cam.translation.y())
        .Add(world_from_cam.translation.z());
    csv.Add(world_from_cam.rotation.x())
        .Add(world_from_cam.rotation.y())
        .Add(world_from_cam.rotation.z())
        .Add(world_from_cam.rotation.w());
    csv.Add(c.gpr.x()).Add(c.gpr.y()).Add(c.gpr.z());
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

Status WriteLandmarksPly(const std::filesystem::path& path,
                         const std::vector<Eigen::Vector3d>& points, const PlateMap& plates) {
  std::vector<std::pair<Eigen::Vector3d, bool>> out;
  for (const Eigen::Vector3d& p : points) {
    if (p.allFinite()) out.push_back({p, false});
  }
  for (const EdgePoint& p : plates.points) {
    if (p.valid) out.push_back({p.xyz, true});
  }
  std::string text =
      "ply\nformat ascii 1.0\ncomment trisense fused map: metres, frame W (first camera)\n";
  text += "element vertex " + std::to_string(out.size()) + "\n";
  text +=
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar "
      "green\nproperty uchar blue\nend_header\n";
  for (const auto& [p, plate] : out) {
    text += FormatDouble(p.x()) + " " + FormatDouble(p.y()) + " " + FormatDouble(p.z()) +
            (plate ? " 220 30 30\n" : " 160 160 160\n");
  }
  return WriteTextFile(path, text);
}

}  // namespace trisense::core
