#include "core/io/camera_dataset.h"

#include <cmath>

#include "core/io/csv.h"
#include "core/io/yaml_util.h"

namespace trisense::core {

std::string FormatCalib(const CameraModel& c) {
  std::string out =
      "# pinhole + radial-tangential (OpenCV k1 k2 p1 p2), pixel centres at integers\n";
  out += "width: " + std::to_string(c.width) + "\n";
  out += "height: " + std::to_string(c.height) + "\n";
  const std::pair<const char*, double> fields[] = {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
                                                   {"cy", c.cy}, {"k1", c.k1}, {"k2", c.k2},
                                                   {"p1", c.p1}, {"p2", c.p2}, {"fps", c.fps}};
  for (const auto& [name, value] : fields)
    out += std::string(name) + ": " + FormatDouble(value) + "\n";
  // Optional: a global shutter writes none.
  if (c.rolling_shutter_s > 0.0)
    out += "rolling_shutter_s: " + FormatDouble(c.rolling_shutter_s) + "\n";
  return out;
}

Expected<CameraModel> ReadCalib(const std::filesystem::path& path) {
  const std::string file = path.string();
  Expected<YAML::Node> root = LoadYamlFile(file);
  if (!root.ok()) return root.status();
  if (!root->IsMap()) return Status::Error(file + ": expected a map of calibration keys");
  TS_RETURN_IF_ERROR(CheckYamlKeys(file, *root,
                                   {"width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "p1",
                                    "p2", "fps", "rolling_shutter_s"}));
  CameraModel c;
  Expected<int> w = YamlInt(file, *root, "width");
  if (!w.ok()) return w.status();
  Expected<int> h = YamlInt(file, *root, "height");
  if (!h.ok()) return h.status();
  c.width = *w;
  c.height = *h;
  if (c.width <= 0 || c.height <= 0 || c.width > 16384 || c.height > 16384)
    return Status::Error(file + ": width and height must be in [1, 16384] px");
  double* fields[] = {&c.fx, &c.fy, &c.cx, &c.cy, &c.k1, &c.k2, &c.p1, &c.p2, &c.fps};
  const char* names[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "fps"};
  for (size_t i = 0; i < std::size(fields); ++i) {
    Expected<double> v = YamlDouble(file, *root, names[i]);
    if (!v.ok()) return v.status();
    *fields[i] = *v;
  }
  if ((*root)["rolling_shutter_s"]) {
    Expected<double> readout = YamlDouble(file, *root, "rolling_shutter_s");
    if (!readout.ok()) return readout.status();
    if (*readout < 0.0 || *readout > 1.0)
      return Status::Error(file + ": rolling_shutter_s must be in [0, 1] s");
    c.rolling_shutter_s = *readout;
  }
  if (c.fx <= 0 || c.fy <= 0) return Status::Error(file + ": fx and fy must be > 0");
  if (c.fps <= 0) return Status::Error(file + ": fps must be > 0");
  if (c.cx < 0 || c.cx > c.width || c.cy < 0 || c.cy > c.height)
    return Status::Error(file + ": cx, cy: the principal point must lie in the image");
  for (double k : {c.k1, c.k2, c.p1, c.p2}) {
    if (std::abs(k) > 10.0) return Status::Error(file + ": k1, k2, p1, p2 must be in [-10, 10]");
  }
  return c;
}

std::string FormatFrames(const std::vector<FrameRecord>& frames) {
  CsvWriter csv({"index", "t_s", "file"});
  for (const FrameRecord& f : frames) {
    csv.Add(f.index).Add(f.t_s).Add(f.file);
    csv.EndRow();
  }
  return csv.text();
}

Expected<std::vector<FrameRecord>> ReadFrames(const std::filesystem::path& path) {
  Expected<CsvTable> table = CsvTable::Read(path, {"index", "t_s", "file"});
  if (!table.ok()) return table.status();
  std::vector<FrameRecord> frames;
  for (size_t r = 0; r < table->rows(); ++r) {
    Expected<long long> index = table->Integer(r, "index");
    if (!index.ok()) return index.status();
    Expected<double> t = table->Double(r, "t_s");
    if (!t.ok()) return t.status();
    if (!frames.empty() && *t <= frames.back().t_s) {
      return Status::Error(path.string() + ": row " + std::to_string(r + 2) +
                           ": t_s must increase");
    }
    if (*index < 0 || *index > 100000000 || (!frames.empty() && *index <= frames.back().index))
      return Status::Error(path.string() + ": row " + std::to_string(r + 2) +
                           ": index must increase from 0");
    const std::string file = *table->String(r, "file");
    if (file.empty() || file[0] == '/' || file.find("..") != std::string::npos)
      return Status::Error(path.string() + ": row " + std::to_string(r + 2) +
                           ": file must be a path inside camera/");
    frames.push_back({static_cast<int>(*index), *t, file});
  }
  return frames;
}

}  // namespace trisense::core
