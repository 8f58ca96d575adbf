#include "eval/metrics/map_metrics.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "core/io/csv.h"
#include "core/io/ply.h"
#include "eval/stats/summary_json.h"
#include "sim/surface/deck_surface.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

// The true deck surface from truth.json's deck_surface (flat without one).
sim::DeckSurface TrueSurface(const json& truth) {
  sim::DeckConfig deck;
  std::vector<double> x, step;
  if (truth.contains("deck_surface")) {
    const json& d = truth["deck_surface"];
    deck.length_m = d.value("length_m", deck.length_m);
    deck.cross_slope = d.value("cross_slope", 0.0);
    deck.crown_y_m = d.value("crown_y_m", 0.0);
    deck.grade = d.value("grade", 0.0);
    deck.vertical_curve_m = d.value("vertical_curve_m", 0.0);
    for (const json& j : d.value("joints", json::array())) {
      x.push_back(j["x_m"].get<double>());
      step.push_back(j["step_m"].get<double>());
    }
  }
  return sim::DeckSurface(deck, x, step);
}

struct PlateOutline {
  std::array<Eigen::Vector3d, 4> corners;
  Eigen::Vector3d Centre() const {
    return 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
  }
  // The direction of the long sides, in the deck's plane (radians, mod pi).
  double Yaw() const {
    const Eigen::Vector3d a = corners[1] - corners[0], b = corners[2] - corners[1];
    const Eigen::Vector3d& longer = a.head<2>().norm() >= b.head<2>().norm() ? a : b;
    return std::atan2(longer.y(), longer.x());
  }
};

Expected<std::vector<PlateOutline>> TruePlates(const fs::path& truth_dir) {
  std::vector<PlateOutline> out;
  try {
    const YAML::Node root = YAML::LoadFile((truth_dir / "landmarks.yaml").string());
    for (const YAML::Node& p : root["plates"]) {
      PlateOutline o;
      for (int i = 0; i < 4; ++i)
        o.corners[i] = {p["corners"][i][0].as<double>(), p["corners"][i][1].as<double>(),
                        p["corners"][i][2].as<double>()};
      out.push_back(o);
    }
  } catch (const YAML::Exception& e) {
    return Status::Error((truth_dir / "landmarks.yaml").string() + ": " + e.what());
  }
  return out;
}

// The difference of two yaws mod pi (a plate is the same turned by 180 degrees).
double YawDifference(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  return std::min(d, M_PI - d);
}

// The exported map points' (grey; the plates' red points stand on them)
// distance from the true deck surface.
Status PointErrors(const fs::path& ply_path, const sim::DeckSurface& surface,
                   const core::Sim3d& deck_from_w, json* m) {
  Expected<core::PlyMesh> ply = core::ReadPly(ply_path);
  if (!ply.ok()) return ply.status();
  std::vector<double> off;
  size_t far = 0;
  for (size_t i = 0; i < ply->vertices.size(); ++i) {
    const bool plate = !ply->colours.empty() && ply->colours[i][0] > 200 && ply->colours[i][1] < 80;
    if (plate) continue;
    const Eigen::Vector3d x = deck_from_w * ply->vertices[i];
    const double d = std::abs(x.z() - surface.Height(x.x(), x.y()));
    off.push_back(d);
    far += d > kMapPointFarM;
  }
  (*m)["map_points"] = off.size();
  (*m)["map_surface_error_m"] = SummaryJson(off);
  (*m)["map_points_beyond_5cm"] =
      off.empty() ? json(nullptr) : json(static_cast<double>(far) / off.size());
  return Status::Ok();
}

// fused/plates.csv in the deck frame: each plate's whole outline (visit -1)
// and its outline on each visit.
struct FusedOutlines {
  std::map<int, PlateOutline> whole;
  std::map<int, std::vector<PlateOutline>> visits;
};
Expected<FusedOutlines> ReadFusedOutlines(const fs::path& path, const core::Sim3d& deck_from_w) {
  Expected<core::CsvTable> table = core::CsvTable::Read(path, {"plate", "visit"});
  if (!table.ok()) return table.status();
  FusedOutlines out;
  for (size_t r = 0; r < table->rows(); ++r) {
    PlateOutline o;
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector3d w;
      for (int a = 0; a < 3; ++a) {
        const std::string col = "c" + std::to_string(c) + "_" + "xyz"[a] + "_m";
        Expected<double> v = table->Double(r, col);
        if (!v.ok()) return v.status();
        w[a] = *v;
      }
      o.corners[c] = deck_from_w * w;
    }
    const int plate = static_cast<int>(*table->Integer(r, "plate"));
    if (*table->Integer(r, "visit") < 0) {
      out.whole[plate] = o;
    } else {
      out.visits[plate].push_back(o);
    }
  }
  return out;
}

}  // namespace

Expected<json> MapErrors(const fs::path& truth_dir, const fs::path& fused_dir, const json& truth,
                         const core::Sim3d& deck_from_w) {
  json m = json::object();
  if (fs::exists(fused_dir / "landmarks.ply"))
    TS_RETURN_IF_ERROR(
        PointErrors(fused_dir / "landmarks.ply", TrueSurface(truth), deck_from_w, &m));
  // The plates: each fused one (visit -1) paired with the nearest true one.
  if (!fs::exists(fused_dir / "plates.csv")) return m;
  Expected<std::vector<PlateOutline>> truths = TruePlates(truth_dir);
  if (!truths.ok()) return truths.status();
  Expected<FusedOutlines> fused = ReadFusedOutlines(fused_dir / "plates.csv", deck_from_w);
  if (!fused.ok()) return fused.status();
  std::vector<double> centre_err, yaw_err, visit_offset;
  std::vector<char> used(truths->size(), 0);
  for (const auto& [id, o] : fused->whole) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t t = 0; t < truths->size(); ++t) {
      const double d = (o.Centre() - (*truths)[t].Centre()).norm();
      if (!used[t] && d < best_d) {
        best_d = d;
        best = static_cast<int>(t);
      }
    }
    if (best < 0) continue;
    used[best] = 1;
    centre_err.push_back(best_d);
    yaw_err.push_back(YawDifference(o.Yaw(), (*truths)[best].Yaw()) * 180.0 / M_PI);
  }
  for (const auto& [id, list] : fused->visits) {
    for (size_t a = 0; a < list.size(); ++a) {
      for (size_t b = a + 1; b < list.size(); ++b)
        visit_offset.push_back((list[a].Centre() - list[b].Centre()).norm());
    }
  }
  m["plates_true"] = truths->size();
  m["plates_fused"] = fused->whole.size();
  m["plate_centre_error_m"] = SummaryJson(centre_err);
  m["plate_yaw_error_deg"] = SummaryJson(yaw_err);
  m["plate_pass_offset_m"] = SummaryJson(visit_offset);
  return m;
}

}  // namespace trisense::eval
