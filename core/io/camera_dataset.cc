#include "core/io/camera_dataset.h"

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
  return out;
}

Expected<CameraModel> ReadCalib(const std::filesystem::path& path) {
  const std::string file = path.string();
  Expected<YAML::Node> root = LoadYamlFile(file);
  if (!root.ok()) return root.status();
  if (!root->IsMap()) return Status::Error(file + ": expected a map of calibration keys");
  CameraModel c;
  Expected<int> w = YamlInt(file, *root, "width");
  if (!w.ok()) return w.status();
  Expected<int> h = YamlInt(file, *root, "height");
  if (!h.ok()) return h.status();
  c.width = *w;
  c.height = *h;
  if (c.width <= 0 || c.height <= 0) return Status::Error(file + ": width and height must be > 0");
  double* fields[] = {&c.fx, &c.fy, &c.cx, &c.cy, &c.k1, &c.k2, &c.p1, &c.p2, &c.fps};
  const char* names[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "fps"};
  for (size_t i = 0; i < std::size(fields); ++i) {
    Expected<double> v = YamlDouble(file, *root, names[i]);
    if (!v.ok()) return v.status();
    *fields[i] = *v;
  }
  if (c.fx <= 0 || c.fy <= 0) return Status::Error(file + ": fx and fy must be > 0");
  if (c.fps <= 0) return Status::Error(file + ": fps must be > 0");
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
    frames.push_back({static_cast<int>(*index), *t, *table->String(r, "file")});
  }
  return frames;
}

}  // namespace trisense::core
