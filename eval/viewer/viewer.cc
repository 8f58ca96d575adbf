#include "eval/viewer/viewer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string_view>

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/geometry/alignment.h"
#include "core/gpr/display_chain.h"
#include "core/gpr/radargram_image.h"
#include "core/image_edges/plate_edges.h"
#include "core/io/camera_dataset.h"
#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/file_util.h"
#include "core/io/image.h"
#include "core/io/ply.h"
#include "core/io/tum.h"
#include "eval/json_file/json_file.h"
#include "eval/metrics/metrics.h"
#include "sim/raster/scene_snapshot.h"

namespace trisense::eval {

// viewer_assets.cc, generated from web/ and npm's three.
std::string_view ViewerHtml();
std::string_view ViewerJs();
std::string_view ViewerCss();
std::string_view ThreeJs();
std::string_view OrbitControlsJs();

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

constexpr int kOverlayChunk = 100;     // frames per overlay file
constexpr int kMaxTrackPoints = 6000;  // GPR origins drawn in 3D
constexpr int kCurtainColumns = 1200;
constexpr int kCurtainTextureWidth = 1024;
constexpr int kCurtainTextureHeight = 160;
constexpr int kRadargramMaxWidth = 2400;
constexpr int kRadargramMaxHeight = 300;

// Coordinates as one flat list, rounded to `per_m` steps a metre (0.1 mm by
// default: a third of the size of full precision).
json Flat(const std::vector<Eigen::Vector3d>& points, double per_m = 1e4) {
  json out = json::array();
  for (const Eigen::Vector3d& p : points) {
    for (int i = 0; i < 3; ++i) out.push_back(std::round(p[i] * per_m) / per_m);
  }
  return out;
}

// The frame the world view is drawn in: the deck frame when the run has a
// truth (the fused frame W aligned onto it as the metrics align it, by the
// GPR origins), else W turned so that the deck plane's normal is up.
struct DisplayFrame {
  core::Sim3d from_w;
  bool deck = false;
};

DisplayFrame ChooseDisplayFrame(const fs::path& run, const std::vector<Eigen::Vector3d>& map,
                                const std::vector<Eigen::Vector3d>& cameras) {
  DisplayFrame d;
  std::vector<Eigen::Vector3d> a, b;
  if (fs::exists(run / "truth" / "gpr_scans.csv") &&
      MatchScans(run / "fused", run / "truth", &a, &b).ok() && a.size() >= 3) {
    d.from_w = core::AlignUmeyama(a, b, false);
    d.deck = true;
    return d;
  }
  Eigen::Vector3d viewer = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : cameras) viewer += c / std::max<size_t>(1, cameras.size());
  Eigen::Vector3d up = -Eigen::Vector3d::UnitY();  // W is the first camera: y points down
  double offset = 0.0;
  if (map.size() >= 3) core::FitPlane(map, viewer, &up, &offset);
  d.from_w.rigid.rotation = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ());
  return d;
}

// fused/frame_overlays.csv as one JS file per kOverlayChunk frames, each
// calling TRISENSE_OVERLAYS(chunk, {frame: {f: [u, v, ...], o: [[...]], e: [...]}}).
Status WriteOverlayChunks(const fs::path& fused, const fs::path& out, int frames, int* chunks) {
  *chunks = (frames + kOverlayChunk - 1) / kOverlayChunk;
  std::vector<json> per_chunk(*chunks, json::object());
  const fs::path csv_path = fused / "frame_overlays.csv";
  if (fs::exists(csv_path)) {
    Expected<core::CsvTable> csv =
        core::CsvTable::Read(csv_path, {"frame", "kind", "group", "u_px", "v_px"});
    if (!csv.ok()) return csv.status();
    std::map<std::pair<int, int>, size_t> outline_of;  // (frame, group) -> index in "o"
    for (size_t r = 0; r < csv->rows(); ++r) {
      Expected<long long> frame = csv->Integer(r, "frame");
      Expected<long long> group = csv->Integer(r, "group");
      Expected<double> u = csv->Double(r, "u_px");
      Expected<double> v = csv->Double(r, "v_px");
      Expected<std::string> kind = csv->String(r, "kind");
      for (const Status& s : {frame.status(), group.status(), u.status(), v.status()}) {
        if (!s.ok()) return s;
      }
      if (*frame < 0 || *frame >= frames)
        return Status::Error(csv_path.string() + ": frame " + std::to_string(*frame) +
                             " is not in frames.csv");
      json& f = per_chunk[*frame / kOverlayChunk][std::to_string(*frame)];
      const double uu = std::round(*u * 10) / 10, vv = std::round(*v * 10) / 10;
      if (*kind == "feature" || *kind == "edge_point") {
        json& list = f[*kind == "feature" ? "f" : "e"];
        list.push_back(uu);
        list.push_back(vv);
      } else if (*kind == "outline") {
        json& outlines = f["o"];
        const auto key = std::make_pair(static_cast<int>(*frame), static_cast<int>(*group));
        if (!outline_of.count(key)) {
          outline_of[key] = outlines.size();
          outlines.push_back(json::array());
        }
        outlines[outline_of[key]].push_back(uu);
        outlines[outline_of[key]].push_back(vv);
      }
    }
  }
  fs::create_directories(out / "overlays");
  for (int c = 0; c < *chunks; ++c) {
    char name[32];
    std::snprintf(name, sizeof(name), "%04d.js", c);
    TS_RETURN_IF_ERROR(core::WriteTextFile(
        out / "overlays" / name,
        "TRISENSE_OVERLAYS(" + std::to_string(c) + "," + per_chunk[c].dump() + ");\n"));
  }
  return Status::Ok();
}

// The truth's plates: four corners each, deck frame.
std::vector<std::vector<Eigen::Vector3d>> TruthPlates(const fs::path& path) {
  std::vector<std::vector<Eigen::Vector3d>> plates;
  if (!fs::exists(path)) return plates;
  try {
    const YAML::Node root = YAML::LoadFile(path.string());
    const YAML::Node list = root["plates"] ? root["plates"] : root;
    for (const YAML::Node& p : list) {
      std::vector<Eigen::Vector3d> corners;
      for (const YAML::Node& c : p["corners"])
        corners.emplace_back(c[0].as<double>(), c[1].as<double>(), c[2].as<double>());
      if (corners.size() == 4) plates.push_back(corners);
    }
  } catch (const YAML::Exception&) {
    plates.clear();
  }
  return plates;
}

std::string Base64(const std::vector<std::uint8_t>& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (bytes[i] << 16) | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) |
                            (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

sim::SnapshotVertex V(const Eigen::Vector3d& p, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return {p, {{r, g, b}}};
}

// Camera frames, referenced where they lie (loaded on demand by the page).
json CameraSection(const fs::path& dataset, const core::CameraModel& camera,
                   const std::vector<core::FrameRecord>& frames, bool* images) {
  json files = json::array(), times = json::array();
  for (const core::FrameRecord& f : frames) {
    files.push_back("../dataset/camera/" + f.file);
    times.push_back(f.t_s);
  }
  *images = !frames.empty() && fs::exists(dataset / "camera" / frames.front().file);
  return {{"width", camera.width}, {"height", camera.height}, {"fps", camera.fps},
          {"images", *images},     {"files", files},          {"t_s", times}};
}

// Synchronisation: each posed frame's scan (fusion.json frame_scans).
json SyncSection(const json& fusion, size_t frames) {
  std::vector<int> pose_of_frame(frames, -1);
  json frame_scan = json::array();
  const std::vector<int> frame_index = fusion.value("frame_index", std::vector<int>());
  const std::vector<double> frame_scans = fusion.value("frame_scans", std::vector<double>());
  for (size_t k = 0; k < frame_index.size(); ++k) {
    if (frame_index[k] >= 0 && frame_index[k] < static_cast<int>(frames))
      pose_of_frame[frame_index[k]] = static_cast<int>(k);
  }
  for (size_t f = 0; f < frames; ++f) {
    const int k = pose_of_frame[f];
    if (k >= 0 && k < static_cast<int>(frame_scans.size()))
      frame_scan.push_back(frame_scans[k]);  // unrounded: the page rounds it once
    else
      frame_scan.push_back(nullptr);
  }
  return {{"pose_of_frame", pose_of_frame},
          {"frame_of_pose", frame_index},
          {"scan_of_frame", frame_scan}};
}

// The radargram, processed as everywhere else, one image column per scan up
// to a width: out/radargram.png.
Expected<json> RadargramSection(const core::Bscan& b, const core::DztHeader& h,
                                const fs::path& out) {
  const int rg_w = std::min(b.scans, kRadargramMaxWidth);
  const int rg_h = std::min(b.samples, kRadargramMaxHeight);
  const std::vector<std::uint8_t> grey = core::RadargramGreyLevels(b, 99.0, rg_w, rg_h);
  core::ImageRgb8 radargram(rg_w, rg_h);
  for (size_t i = 0; i < grey.size(); ++i) std::fill_n(&radargram.data[3 * i], 3, grey[i]);
  TS_RETURN_IF_ERROR(core::WritePng(out / "radargram.png", radargram));
  return json{{"png", "radargram.png"}, {"width", rg_w},
              {"height", rg_h},         {"scans", b.scans},
              {"samples", b.samples},   {"scans_per_m", h.rhf_spm},
              {"dt_ns", b.dt_ns},       {"t_first_ns", b.t_first_ns},
              {"eps_r", h.rhf_epsr},    {"antenna", h.rh_antname}};
}

// Events: the radargram's plate bars and the matched TSSMs.
Status AddEvents(const fs::path& fused, json* data) {
  json bars = json::array(), tssms = json::array();
  if (fs::exists(fused / "gpr_bars.csv")) {
    Expected<core::CsvTable> t =
        core::CsvTable::Read(fused / "gpr_bars.csv", {"start_scan", "end_scan"});
    if (!t.ok()) return t.status();
    for (size_t r = 0; r < t->rows(); ++r)
      bars.push_back({*t->Double(r, "start_scan"), *t->Double(r, "end_scan")});
  }
  if (fs::exists(fused / "tssm.csv")) {
    Expected<core::CsvTable> t = core::CsvTable::Read(fused / "tssm.csv", {"p", "scan", "frame"});
    if (!t.ok()) return t.status();
    for (size_t r = 0; r < t->rows(); ++r)
      tssms.push_back({{"p", *t->Integer(r, "p")},
                       {"scan", *t->Double(r, "scan")},
                       {"frame", *t->Integer(r, "frame")}});
  }
  (*data)["bars"] = bars;
  (*data)["tssms"] = tssms;
  return Status::Ok();
}

// The fused world in frame W: camera centres, GPR origins, map and plate points.
struct FusedWorld {
  std::vector<Eigen::Vector3d> cams, gprs, map, plate_points;
};
Expected<FusedWorld> ReadFusedWorld(const fs::path& fused) {
  FusedWorld w;
  if (fs::exists(fused / "camera_trajectory.tum")) {
    Expected<std::vector<core::StampedPose>> t = core::ReadTum(fused / "camera_trajectory.tum");
    if (!t.ok()) return t.status();
    for (const core::StampedPose& p : *t) w.cams.push_back(p.world_from_sensor.translation);
  }
  if (fs::exists(fused / "gpr_scans.csv")) {
    Expected<core::CsvTable> t =
        core::CsvTable::Read(fused / "gpr_scans.csv", {"x_m", "y_m", "z_m"});
    if (!t.ok()) return t.status();
    for (size_t r = 0; r < t->rows(); ++r)
      w.gprs.emplace_back(*t->Double(r, "x_m"), *t->Double(r, "y_m"), *t->Double(r, "z_m"));
  }
  if (fs::exists(fused / "landmarks.ply")) {
    Expected<core::PlyMesh> ply = core::ReadPly(fused / "landmarks.ply");
    if (!ply.ok()) return ply.status();
    for (size_t i = 0; i < ply->vertices.size(); ++i) {
      const bool plate =
          !ply->colours.empty() && ply->colours[i][0] > 200 && ply->colours[i][1] < 80;
      (plate ? w.plate_points : w.map).push_back(ply->vertices[i]);
    }
  }
  return w;
}

// The curtain: the radargram from time zero down, hung from the GPR track.
struct Curtain {
  core::ImageRgb8 texture;
  std::vector<Eigen::Vector3d> top;  // GPR origins, one per column
  json u = json::array();            // each column's place in the texture
  double top_m = 0.0, depth_m = 0.0;
};
Curtain MakeCurtain(const core::Bscan& b, double v_m_per_ns,
                    const std::vector<Eigen::Vector3d>& gprs) {
  Curtain c;
  const int first =
      std::clamp(static_cast<int>(std::ceil(-b.t_first_ns / b.dt_ns)), 0, b.samples - 1);
  c.top_m = 0.5 * v_m_per_ns * std::max(0.0, b.t_first_ns + first * b.dt_ns);
  c.depth_m = 0.5 * v_m_per_ns * std::max(0.0, b.t_first_ns + (b.samples - 1) * b.dt_ns);
  const int tex_w = std::min(b.scans, kCurtainTextureWidth);
  const int tex_h = std::min(b.samples - first, kCurtainTextureHeight);
  const std::vector<std::uint8_t> full = core::RadargramGreyLevels(b, 99.0, tex_w, b.samples);
  c.texture = core::ImageRgb8(tex_w, tex_h);
  for (int y = 0; y < tex_h; ++y) {
    const int k = first + (tex_h > 1 ? y * (b.samples - 1 - first) / (tex_h - 1) : 0);
    for (int x = 0; x < tex_w; ++x)
      std::fill_n(c.texture.Pixel(x, y), 3, full[static_cast<size_t>(k) * tex_w + x]);
  }
  const int columns = std::min<int>(kCurtainColumns, static_cast<int>(gprs.size()));
  for (int col = 0; col < columns && columns >= 2; ++col) {
    const size_t j = static_cast<size_t>(
        std::lround(static_cast<double>(col) * (gprs.size() - 1) / (columns - 1)));
    c.top.push_back(gprs[j]);
    c.u.push_back(std::round(1e5 * (j + 0.5) / b.scans) / 1e5);
  }
  return c;
}

// The fusion's per-stage figures (the numbers of each stage's report).
json StagesSection(const json& fusion) {
  json stages = json::object();
  for (const auto& [name, stage] : fusion["stages"].items()) {
    json s = {{"wall_s", stage.value("wall_s", 0.0)}};
    for (const auto& [k, v] : stage.items()) {
      if (v.is_number() && k != "wall_s") s[k] = v;
    }
    stages[name] = s;
  }
  return stages;
}

// The world view as a picture (world.png), in the display frame.
sim::SnapshotScene WorldSnapshot(const FusedWorld& w, const std::vector<Eigen::Vector3d>& gpr_drawn,
                                 const std::vector<Eigen::Vector3d>& truth_cams,
                                 const std::vector<std::vector<Eigen::Vector3d>>& truth_plates,
                                 const Curtain& curtain) {
  sim::SnapshotScene scene;
  for (const Eigen::Vector3d& p : w.map) scene.points.push_back(V(p, 150, 150, 150));
  for (const Eigen::Vector3d& p : w.plate_points) scene.points.push_back(V(p, 220, 30, 30));
  const auto polyline = [&](const std::vector<Eigen::Vector3d>& pts, std::uint8_t r, std::uint8_t g,
                            std::uint8_t bl) {
    std::vector<sim::SnapshotVertex> line;
    for (const Eigen::Vector3d& p : pts) line.push_back(V(p, r, g, bl));
    if (line.size() >= 2) scene.polylines.push_back(line);
  };
  polyline(w.cams, 40, 90, 220);
  polyline(gpr_drawn, 240, 140, 20);
  polyline(truth_cams, 30, 160, 60);
  for (auto corners : truth_plates) {
    corners.push_back(corners.front());
    polyline(corners, 200, 20, 20);
  }
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  constexpr int kSnapshotRows = 24;
  const int tex_w = curtain.texture.width, tex_h = curtain.texture.height;
  for (size_t c = 0; c + 1 < curtain.top.size(); ++c) {
    const auto vertex = [&](size_t column, int row) {
      const int x = std::min(tex_w - 1, static_cast<int>(curtain.u[column].get<double>() * tex_w));
      const int y = row * (tex_h - 1) / kSnapshotRows;
      const std::uint8_t g = curtain.texture.Pixel(x, y)[0];
      const double depth = curtain.top_m + (curtain.depth_m - curtain.top_m) * row / kSnapshotRows;
      return V(curtain.top[column] + depth * down, g, g, g);
    };
    for (int r = 0; r < kSnapshotRows; ++r) {
      scene.triangles.push_back({vertex(c, r), vertex(c + 1, r), vertex(c + 1, r + 1)});
      scene.triangles.push_back({vertex(c, r), vertex(c + 1, r + 1), vertex(c, r + 1)});
    }
  }
  return scene;
}

// The deck plans (RUN_DIR/map/, `trisense map`), when the run has them: the
// plans referenced where they lie, the lanes, picks, plates and the frames'
// centres in the plan frame P.
Expected<json> PlansSection(const fs::path& run) {
  const fs::path map_dir = run / "map";
  if (!fs::exists(map_dir / "map.json")) return json(nullptr);
  Expected<json> map = ReadJsonFile(map_dir / "map.json");
  if (!map.ok()) return map.status();
  json out;
  out["extent_m"] = (*map)["extent_m"];
  out["surface"] = (*map)["surface"].is_null()
                       ? json(nullptr)
                       : json("../map/" + (*map)["surface"]["png"].get<std::string>());
  out["gpr"] = "../map/" + (*map)["gpr_slice"]["png"].get<std::string>();
  out["top_mat_depth_m"] = (*map)["gpr_slice"]["top_mat_depth_m"];
  json lanes = json::array();
  for (const json& l : (*map)["lanes"]) {
    json flat = json::array();
    for (const json& p : l["xy_m"]) {
      flat.push_back(p[0]);
      flat.push_back(p[1]);
    }
    lanes.push_back(flat);
  }
  out["lanes"] = lanes;
  out["frames"] = (*map)["frames"];
  Expected<core::CsvTable> picks =
      core::CsvTable::Read(map_dir / "rebar_picks.csv", {"x_m", "y_m"});
  if (!picks.ok()) return picks.status();
  json flat = json::array();
  for (size_t r = 0; r < picks->rows(); ++r) {
    flat.push_back(*picks->Double(r, "x_m"));
    flat.push_back(*picks->Double(r, "y_m"));
  }
  out["picks"] = flat;
  Expected<core::CsvTable> plates = core::CsvTable::Read(
      map_dir / "plates.csv",
      {"visit", "c0_x_m", "c0_y_m", "c1_x_m", "c1_y_m", "c2_x_m", "c2_y_m", "c3_x_m", "c3_y_m"});
  if (!plates.ok()) return plates.status();
  json outlines = json::array();
  for (size_t r = 0; r < plates->rows(); ++r) {
    if (*plates->Integer(r, "visit") != -1) continue;
    json poly = json::array();
    for (int c = 0; c < 4; ++c) {
      poly.push_back(*plates->Double(r, "c" + std::to_string(c) + "_x_m"));
      poly.push_back(*plates->Double(r, "c" + std::to_string(c) + "_y_m"));
    }
    outlines.push_back(poly);
  }
  out["plates"] = outlines;
  return out;
}

// data.js and the page's own files.
Status WritePage(const fs::path& out, const json& data) {
  TS_RETURN_IF_ERROR(
      core::WriteTextFile(out / "data.js", "window.TRISENSE = " + data.dump() + ";\n"));
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "index.html", std::string(ViewerHtml())));
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "viewer.js", std::string(ViewerJs())));
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "viewer.css", std::string(ViewerCss())));
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "three.min.js", std::string(ThreeJs())));
  return core::WriteTextFile(out / "OrbitControls.js", std::string(OrbitControlsJs()));
}

// The world view: fused poses, GPR origins and map in the display frame,
// the GPR track thinned for drawing, and the radargram's curtain under it.
struct WorldView {
  FusedWorld w;
  DisplayFrame display;
  std::vector<Eigen::Vector3d> gpr_drawn;
  Curtain curtain;
  json section;
};
Expected<WorldView> WorldSection(const fs::path& run, const fs::path& fused, const core::Bscan& b,
                                 const core::DztHeader& h) {
  Expected<FusedWorld> world = ReadFusedWorld(fused);
  if (!world.ok()) return world.status();
  WorldView v{std::move(*world), {}, {}, {}, {}};
  FusedWorld& w = v.w;
  v.display = ChooseDisplayFrame(run, w.map, w.cams);
  for (std::vector<Eigen::Vector3d>* points : {&w.cams, &w.gprs, &w.map, &w.plate_points}) {
    for (Eigen::Vector3d& p : *points) p = v.display.from_w * p;
  }
  const int gpr_step = std::max<int>(1, static_cast<int>(w.gprs.size()) / kMaxTrackPoints);
  for (size_t j = 0; j < w.gprs.size(); j += gpr_step) v.gpr_drawn.push_back(w.gprs[j]);
  const double v_m_per_ns = 0.299792458 / std::sqrt(std::max(1.0f, h.rhf_epsr));
  v.curtain = MakeCurtain(b, v_m_per_ns, w.gprs);
  // The curtain's texture inline: WebGL does not take images from file:// pages.
  v.section = {
      {"frame", v.display.deck ? "deck (fused W aligned onto it by the GPR origins)"
                               : "W (first camera), deck normal up"},
      {"cameras", Flat(w.cams)},
      {"gpr", Flat(v.gpr_drawn)},
      {"gpr_step", gpr_step},
      {"map", Flat(w.map, 1e3)},
      {"plate_points", Flat(w.plate_points)},
      {"curtain",
       {{"top", Flat(v.curtain.top)},
        {"u", v.curtain.u},
        {"top_m", v.curtain.top_m},
        {"depth_m", v.curtain.depth_m},
        {"texture", "data:image/png;base64," + Base64(core::EncodePng(v.curtain.texture))}}}};
  return v;
}

// The truth, when the run has it (the display frame is then the deck's):
// camera centres and plates.
struct TruthView {
  std::vector<Eigen::Vector3d> cams;
  std::vector<std::vector<Eigen::Vector3d>> plates;
  json section;
};
Expected<TruthView> TruthSection(const fs::path& run, const DisplayFrame& display) {
  TruthView t;
  if (!display.deck) return t;
  Expected<std::vector<core::StampedPose>> poses =
      core::ReadTum(run / "truth" / "camera_poses.tum");
  if (!poses.ok()) return poses.status();
  for (const core::StampedPose& p : *poses) t.cams.push_back(p.world_from_sensor.translation);
  t.plates = TruthPlates(run / "truth" / "landmarks.yaml");
  json plates = json::array();
  for (const auto& corners : t.plates) plates.push_back(Flat(corners));
  t.section = {{"cameras", Flat(t.cams)}, {"plates", plates}};
  return t;
}

}  // namespace

Expected<ViewerSummary> WriteViewer(const fs::path& run) {
  const fs::path dataset = run / "dataset";
  const fs::path fused = run / "fused";
  if (!fs::exists(dataset / "camera" / "frames.csv"))
    return Status::Error(run.string() + ": not a run folder (no dataset/camera/frames.csv)");
  if (!fs::exists(fused / "fusion.json"))
    return Status::Error(run.string() + ": no fused/fusion.json (run `trisense fuse` first)");
  Expected<core::CameraModel> camera = core::ReadCalib(dataset / "camera" / "calib.yaml");
  if (!camera.ok()) return camera.status();
  Expected<std::vector<core::FrameRecord>> frames =
      core::ReadFrames(dataset / "camera" / "frames.csv");
  if (!frames.ok()) return frames.status();
  Expected<core::DztFile> dzt = core::ReadDzt(dataset / "gpr" / "line.dzt");
  if (!dzt.ok()) return dzt.status();
  Expected<json> fusion = ReadJsonFile(fused / "fusion.json");
  if (!fusion.ok()) return fusion.status();

  Expected<core::StagedDir> out = core::StagedDir::Create(run / "viewer");
  if (!out.ok()) return out.status();
  ViewerSummary summary;
  summary.frames = static_cast<int>(frames->size());
  summary.scans = dzt->scans();
  json data;
  data["run"] = fs::absolute(run).lexically_normal().filename().string();
  data["status"] = fusion->value("status", "failed");
  data["reason"] = fusion->value("reason", "");
  data["failed_stage"] = fusion->value("failed_stage", "");
  data["warnings"] = (*fusion)["warnings"].is_array() ? (*fusion)["warnings"] : json::array();
  data["camera"] = CameraSection(dataset, *camera, *frames, &summary.images);
  data["sync"] = SyncSection(*fusion, frames->size());
  Expected<core::Bscan> b = core::ProcessForDisplay(*dzt, 0, core::DisplayChain());
  if (!b.ok()) return b.status();
  const core::DztHeader& h = dzt->headers[0];
  Expected<json> radargram = RadargramSection(*b, h, out->path());
  if (!radargram.ok()) return radargram.status();
  data["radargram"] = *radargram;
  TS_RETURN_IF_ERROR(AddEvents(fused, &data));

  Expected<WorldView> view = WorldSection(run, fused, *b, h);
  if (!view.ok()) return view.status();
  data["world"] = view->section;
  Expected<TruthView> truth = TruthSection(run, view->display);
  if (!truth.ok()) return truth.status();
  data["truth"] = truth->section;
  summary.truth = view->display.deck;

  // Metrics and the fusion's per-stage figures.
  data["metrics"] = nullptr;
  if (fs::exists(run / "metrics.json")) {
    Expected<json> m = ReadJsonFile(run / "metrics.json");
    if (!m.ok()) return m.status();
    data["metrics"] = *m;
  }
  data["stages"] = StagesSection(*fusion);
  Expected<json> plans = PlansSection(run);
  if (!plans.ok()) return plans.status();
  data["plans"] = *plans;
  summary.plans = !plans->is_null();
  data["fused_ok"] = fusion->value("status", "") == "ok";
  int chunks = 0;
  TS_RETURN_IF_ERROR(WriteOverlayChunks(fused, out->path(), summary.frames, &chunks));
  data["overlays"] = {{"chunk", kOverlayChunk}, {"chunks", chunks}};

  const sim::SnapshotScene scene =
      WorldSnapshot(view->w, view->gpr_drawn, truth->cams, truth->plates, view->curtain);
  TS_RETURN_IF_ERROR(core::WritePng(
      out->path() / "world.png",
      sim::RenderSnapshot(scene, sim::FramingView(scene, Eigen::Vector3d::UnitZ(), 1280, 720))));
  TS_RETURN_IF_ERROR(WritePage(out->path(), data));
  TS_RETURN_IF_ERROR(out->Commit());
  return summary;
}

}  // namespace trisense::eval
