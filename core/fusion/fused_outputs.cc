#include "core/fusion/fused_outputs.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/gpr/radargram_image.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"

namespace trisense::core {

namespace {

static_assert(std::endian::native == std::endian::little,
              "binary PLY files are written as the machine stores numbers");

// A binary little-endian PLY under construction.
class BinaryPly {
 public:
  explicit BinaryPly(const std::string& comment) {
    header_ = "ply\nformat binary_little_endian 1.0\ncomment " + comment + "\n";
  }
  void Element(const std::string& name, size_t count, const std::string& properties) {
    header_ += "element " + name + " " + std::to_string(count) + "\n" + properties;
  }
  template <typename T>
  void Put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    body_.append(bytes, sizeof(T));
  }
  void PutVertex(const Eigen::Vector3d& p, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    Put(static_cast<float>(p.x()));
    Put(static_cast<float>(p.y()));
    Put(static_cast<float>(p.z()));
    Put(r);
    Put(g);
    Put(b);
  }
  Status Write(const std::filesystem::path& path) const {
    return WriteTextFile(path, header_ + "end_header\n" + body_);
  }

 private:
  std::string header_;
  std::string body_;
};

constexpr const char* kColouredVertex =
    "property float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n";

}  // namespace

Status WriteCameraTrajectory(const std::filesystem::path& path, const CameraTrack& track) {
  std::vector<StampedPose> poses;
  for (size_t k = 0; k < track.cam_from_world.size(); ++k)
    poses.push_back({track.t_s[k], track.cam_from_world[k].Inverse()});
  return WriteTum(path, poses);
}

Status WriteGprScans(const std::filesystem::path& path, const std::vector<GeorefScan>& scans,
                     const std::vector<double>& sigma_m) {
  CsvWriter csv({"j", "l_m", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw", "posed", "sigma_m"});
  for (size_t i = 0; i < scans.size(); ++i) {
    const GeorefScan& s = scans[i];
    const Eigen::Vector3d& t = s.world_from_gpr.translation;
    const Eigen::Quaterniond& q = s.world_from_gpr.rotation;
    csv.Add(s.j).Add(s.l_m).Add(t.x()).Add(t.y()).Add(t.z()).Add(q.x()).Add(q.y()).Add(q.z()).Add(
        q.w());
    csv.Add(s.posed ? 1 : 0).Add(sigma_m[i]);
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

Status WriteTssms(const std::filesystem::path& path, const std::vector<Tssm>& tssms,
                  const CameraTrack& track, const std::vector<double>& sigma_m) {
  CsvWriter csv({"p",        "scan",   "l_m",     "frame",   "alpha",   "plate",  "edge",
                 "entering", "t_s",    "cam_x_m", "cam_y_m", "cam_z_m", "cam_qx", "cam_qy",
                 "cam_qz",   "cam_qw", "gpr_x_m", "gpr_y_m", "gpr_z_m", "sigma_m"});
  for (size_t i = 0; i < tssms.size(); ++i) {
    const Tssm& t = tssms[i];
    const Crossing& c = t.crossing;
    const Rigid3d world_from_cam = c.cam_from_world.Inverse();
    csv.Add(t.p)
        .Add(t.scan)
        .Add(t.l_m)
        .Add(track.frame[c.k])
        .Add(c.fraction)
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
    csv.Add(c.gpr.x()).Add(c.gpr.y()).Add(c.gpr.z()).Add(sigma_m[i]);
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

Status WriteLandmarksPly(const std::filesystem::path& path,
                         const std::vector<Eigen::Vector3d>& points,
                         const std::vector<char>& trusted, const PlateMap& plates) {
  std::vector<std::pair<Eigen::Vector3d, bool>> out;
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite() && i < trusted.size() && trusted[i])
      out.push_back({points[i], false});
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

Status WriteTrajectoryPly(const std::filesystem::path& path, const CameraTrack& track,
                          const std::vector<GeorefScan>& scans) {
  const size_t nc = track.cam_from_world.size();
  const size_t ng = scans.size();
  const size_t edges = (nc > 0 ? nc - 1 : 0) + (ng > 0 ? ng - 1 : 0);
  BinaryPly ply(
      "trisense tracks: metres, frame W (first camera); camera centres blue, GPR "
      "origins orange");
  ply.Element("vertex", nc + ng, kColouredVertex);
  ply.Element("edge", edges, "property int vertex1\nproperty int vertex2\n");
  for (const Rigid3d& pose : track.cam_from_world)
    ply.PutVertex(pose.Inverse().translation, 40, 90, 220);
  for (const GeorefScan& s : scans) ply.PutVertex(s.world_from_gpr.translation, 240, 140, 20);
  for (size_t i = 1; i < nc; ++i) {
    ply.Put(static_cast<std::int32_t>(i - 1));
    ply.Put(static_cast<std::int32_t>(i));
  }
  for (size_t i = 1; i < ng; ++i) {
    ply.Put(static_cast<std::int32_t>(nc + i - 1));
    ply.Put(static_cast<std::int32_t>(nc + i));
  }
  return ply.Write(path);
}

Status WriteGprCurtainPly(const std::filesystem::path& path, const std::vector<GeorefScan>& scans,
                          const Bscan& b, double eps_r, const Eigen::Vector3d& up, int max_columns,
                          int max_rows) {
  const int first = std::clamp(static_cast<int>(std::ceil(-b.t_first_ns / b.dt_ns)), 0, b.samples);
  const int scan_count = std::min(b.scans, static_cast<int>(scans.size()));
  const int columns = std::min(scan_count, max_columns);
  const int rows = std::min(b.samples - first, max_rows);
  if (columns < 2 || rows < 2 || !(eps_r > 0.0))
    return Status::Error(path.string() + ": no radargram to hang under the GPR track");
  // Grey levels resampled to the columns (column c shows scan c * scans / columns).
  const std::vector<std::uint8_t> grey = RadargramGreyLevels(b, 99.0, columns, b.samples);
  const double v_m_per_ns = 0.299792458 / std::sqrt(eps_r);
  const Eigen::Vector3d down = -up.normalized();
  BinaryPly ply(
      "trisense radargram curtain: metres, frame W (first camera); rows are depths "
      "v t / 2 below the GPR origin, eps_r " +
      FormatDouble(eps_r));
  ply.Element("vertex", static_cast<size_t>(columns) * rows, kColouredVertex);
  ply.Element("face", static_cast<size_t>(columns - 1) * (rows - 1) * 2,
              "property list uchar int vertex_indices\n");
  for (int c = 0; c < columns; ++c) {
    const int j =
        static_cast<int>(std::lround(static_cast<double>(c) * (scan_count - 1) / (columns - 1)));
    const Eigen::Vector3d& origin = scans[j].world_from_gpr.translation;
    for (int r = 0; r < rows; ++r) {
      const int k = first + static_cast<int>(std::lround(static_cast<double>(r) *
                                                         (b.samples - 1 - first) / (rows - 1)));
      const double depth_m = 0.5 * v_m_per_ns * std::max(0.0, b.t_first_ns + k * b.dt_ns);
      const std::uint8_t g = grey[static_cast<size_t>(k) * columns + c];
      ply.PutVertex(origin + depth_m * down, g, g, g);
    }
  }
  for (int c = 0; c + 1 < columns; ++c) {
    for (int r = 0; r + 1 < rows; ++r) {
      const auto v = [&](int cc, int rr) { return static_cast<std::int32_t>(cc * rows + rr); };
      for (const std::array<std::int32_t, 3>& face :
           {std::array{v(c, r), v(c + 1, r), v(c + 1, r + 1)},
            std::array{v(c, r), v(c + 1, r + 1), v(c, r + 1)}}) {
        ply.Put(static_cast<std::uint8_t>(3));
        for (std::int32_t i : face) ply.Put(i);
      }
    }
  }
  return ply.Write(path);
}

Status WriteFrameOverlays(const std::filesystem::path& path, const CameraModel& camera,
                          const VoResult& vo,
                          const std::vector<std::vector<PlateSighting>>& sightings,
                          const PlateMap& plates) {
  struct Row {
    int frame;
    int kind;  // order within a frame: features, outlines, edge points
    int group;
    Eigen::Vector2d px;
  };
  std::vector<Row> rows;
  for (size_t f = 0; f < vo.frames.size(); ++f) {
    for (const FrameObservation& o : vo.frames[f].observations)
      rows.push_back({static_cast<int>(f), 0, 0, camera.NormalizedToPixel(o.normalized)});
  }
  for (size_t f = 0; f < sightings.size(); ++f) {
    for (size_t i = 0; i < sightings[f].size(); ++i) {
      const PlateSighting& s = sightings[f][i];
      for (size_t c = 0; c < s.corners.size(); ++c) {
        if (s.corner_valid[c])
          rows.push_back({static_cast<int>(f), 1, static_cast<int>(i),
                          camera.NormalizedToPixel(s.corners[c])});
      }
    }
  }
  for (size_t i = 0; i < plates.points.size(); ++i) {
    const EdgePoint& p = plates.points[i];
    for (size_t v = 0; v < p.frames.size(); ++v)
      rows.push_back(
          {p.frames[v], 2, static_cast<int>(i), camera.NormalizedToPixel(p.normalized[v])});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.kind < b.kind;
  });
  constexpr const char* kKinds[] = {"feature", "outline", "edge_point"};
  CsvWriter csv({"frame", "kind", "group", "u_px", "v_px"});
  for (const Row& r : rows) {
    csv.Add(r.frame).Add(std::string(kKinds[r.kind])).Add(r.group);
    csv.Add(std::round(100.0 * r.px.x()) / 100.0).Add(std::round(100.0 * r.px.y()) / 100.0);
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

Status WritePlates(const std::filesystem::path& path, const PlateMap& plates,
                   const std::vector<Rigid3d>& poses, const std::vector<char>& has_pose,
                   const std::vector<double>& frame_t_s) {
  std::vector<std::string> header = {"plate", "visit", "frames", "first_frame", "last_frame"};
  for (int c = 0; c < 4; ++c) {
    for (const char* axis : {"x", "y", "z"})
      header.push_back("c" + std::to_string(c) + "_" + axis + "_m");
  }
  CsvWriter csv(header);
  for (const PlateEdges& plate : plates.plates) {
    // The frames that saw a corner, in time order, cut into visits at gaps.
    std::vector<int> frames;
    for (int c : plate.corner_point) {
      if (c < 0) continue;
      for (int f : plates.points[c].frames) {
        if (f < static_cast<int>(has_pose.size()) && has_pose[f]) frames.push_back(f);
      }
    }
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    if (frames.empty()) continue;
    std::vector<std::pair<int, int>> visits;  // [first, last] frame
    for (int f : frames) {
      if (visits.empty() || frame_t_s[f] - frame_t_s[visits.back().second] > kPlateVisitGapS)
        visits.push_back({f, f});
      visits.back().second = f;
    }
    const auto row = [&](int visit, int first, int last) {
      std::array<Eigen::Vector3d, 4> corner;
      int seen = 0;
      for (int k = 0; k < 4; ++k) {
        const int c = plate.corner_point[k];
        if (c < 0) return;
        std::vector<ViewRay> views;
        const EdgePoint& p = plates.points[c];
        for (size_t i = 0; i < p.frames.size(); ++i) {
          const int f = p.frames[i];
          if (f >= first && f <= last && f < static_cast<int>(has_pose.size()) && has_pose[f])
            views.push_back({poses[f], p.normalized[i]});
        }
        if (views.size() < 3) return;
        const std::optional<Eigen::Vector3d> x = TriangulateDlt(views);
        if (!x) return;
        corner[k] = *x;
        seen = std::max(seen, static_cast<int>(views.size()));
      }
      csv.Add(plate.id).Add(visit).Add(seen).Add(first).Add(last);
      for (const Eigen::Vector3d& x : corner) csv.Add(x.x()).Add(x.y()).Add(x.z());
      csv.EndRow();
    };
    row(-1, frames.front(), frames.back());
    if (visits.size() > 1) {
      for (size_t v = 0; v < visits.size(); ++v)
        row(static_cast<int>(v), visits[v].first, visits[v].second);
    }
  }
  return WriteTextFile(path, csv.text());
}

Expected<std::vector<FusedScan>> ReadGprScans(const std::filesystem::path& path) {
  Expected<CsvTable> t =
      CsvTable::Read(path, {"j", "l_m", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw"});
  if (!t.ok()) return t.status();
  const bool has_posed = t->Column("posed") >= 0, has_sigma = t->Column("sigma_m") >= 0;
  std::vector<FusedScan> out;
  for (size_t r = 0; r < t->rows(); ++r) {
    double v[8];
    const char* names[] = {"l_m", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw"};
    for (int i = 0; i < 8; ++i) {
      Expected<double> x = t->Double(r, names[i]);
      if (!x.ok()) return x.status();
      v[i] = *x;
    }
    Expected<long long> j = t->Integer(r, "j");
    if (!j.ok()) return j.status();
    FusedScan s;
    s.scan.j = static_cast<int>(*j);
    s.scan.l_m = v[0];
    s.scan.world_from_gpr = Rigid3d(Eigen::Quaterniond(v[7], v[4], v[5], v[6]).normalized(),
                                    Eigen::Vector3d(v[1], v[2], v[3]));
    if (has_posed) {
      Expected<long long> posed = t->Integer(r, "posed");
      if (!posed.ok()) return posed.status();
      s.scan.posed = *posed != 0;
    }
    if (has_sigma) {
      Expected<double> sd = t->Double(r, "sigma_m");
      if (!sd.ok()) return sd.status();
      s.sigma_m = *sd;
    }
    out.push_back(s);
  }
  return out;
}

Expected<std::vector<FusedPlate>> ReadPlates(const std::filesystem::path& path) {
  Expected<CsvTable> t =
      CsvTable::Read(path, {"plate", "visit", "frames", "first_frame", "last_frame"});
  if (!t.ok()) return t.status();
  std::vector<FusedPlate> out;
  for (size_t r = 0; r < t->rows(); ++r) {
    FusedPlate p;
    int* ints[] = {&p.plate, &p.visit, &p.frames, &p.first_frame, &p.last_frame};
    const char* int_names[] = {"plate", "visit", "frames", "first_frame", "last_frame"};
    for (int i = 0; i < 5; ++i) {
      Expected<long long> x = t->Integer(r, int_names[i]);
      if (!x.ok()) return x.status();
      *ints[i] = static_cast<int>(*x);
    }
    for (int c = 0; c < 4; ++c) {
      for (int a = 0; a < 3; ++a) {
        Expected<double> x = t->Double(r, "c" + std::to_string(c) + "_" + "xyz"[a] + "_m");
        if (!x.ok()) return x.status();
        p.corners[c][a] = *x;
      }
    }
    out.push_back(p);
  }
  return out;
}

Status WriteGprBars(const std::filesystem::path& path, const std::vector<PlateBar>& bars) {
  CsvWriter csv({"bar", "start_scan", "end_scan", "start_m", "end_m"});
  for (size_t i = 0; i < bars.size(); ++i) {
    const PlateBar& b = bars[i];
    csv.Add(static_cast<int>(i)).Add(b.start_scan).Add(b.end_scan).Add(b.start_m).Add(b.end_m);
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

}  // namespace trisense::core
