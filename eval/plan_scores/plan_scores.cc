#include "eval/plan_scores/plan_scores.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/geometry/alignment.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/stats/order_statistics.h"
#include "eval/json_file/json_file.h"
#include "eval/metrics/metrics.h"
#include "eval/stats/summary_json.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

// A tile is scored when this share of it is mosaic; it is matched when the
// phase correlation's peak stands this high and the shift is under a
// quarter tile.
constexpr double kTileCoveredShare = 0.95;
constexpr double kMinPhaseResponse = 0.05;
// The true orthophoto: this many samples a pixel side (the camera's pixel
// integrates the texture; one sample would alias its grit).
constexpr int kTruthSamples = 2;
// Bars this near a plate's outline (or a lane's end) are not expected found:
// the plate hides them, the migration's aperture is cut short.
constexpr double kHiddenNearPlateM = 0.12;  // the picker's margin (0.1) and the fused plate's error
constexpr double kLaneEndM = 0.1;
// The width share's stations along the deck.
constexpr double kStationM = 0.1;

// P into D: the plan frame through W onto the deck.
struct PlanToDeck {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return r * p + t; }
};

Eigen::Vector3d Vec(const json& a) {
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

// The deck point under plan point (x, y): along P's z axis onto the true surface.
Eigen::Vector2d DeckPoint(const PlanToDeck& to_deck, const sim::DeckSurface& surface, double x,
                          double y) {
  Eigen::Vector3d q = to_deck * Eigen::Vector3d(x, y, 0.0);
  const Eigen::Vector3d n = to_deck.r.col(2);
  for (int it = 0; it < 3 && std::abs(n.z()) > 0.5; ++it)
    q += ((surface.Height(q.x(), q.y()) - q.z()) / n.z()) * n;
  return q.head<2>();
}

// The true deck's sRGB grey at deck points (x, y), in groups of kTruthSamples^2 per pixel.
void TrueGrey(const sim::World& world, const std::vector<float>& x, const std::vector<float>& y,
              std::vector<float>* grey) {
  const int g = kTruthSamples * kTruthSamples;
  const int n = static_cast<int>(x.size());
  std::vector<float> lin(n);
  world.texture().GreyLevels(x.data(), y.data(), n, g, lin.data());
  for (int k = 0; k < n; ++k) {
    for (const sim::Plate& p : world.plates()) {
      const Eigen::Vector2d xy(x[k], y[k]);
      if (!p.Contains(xy)) continue;
      const Eigen::Vector2d uv = p.ToPlate(xy);
      const sim::Rgb a = world.PlateTopAlbedo(p, uv.x(), uv.y());
      lin[k] = 0.2126f * a.r + 0.7152f * a.g + 0.0722f * a.b;
      break;
    }
  }
  grey->assign(n / g, 0.0f);
  for (int k = 0; k < n; ++k)
    (*grey)[k / g] += sim::LinearToSrgb(std::clamp(lin[k], 0.0f, 1.0f)) / g;
}

// Where the surface plan's pixels lie: its spacing and top-left corner in P.
struct SurfaceGrid {
  double px, min_x, max_y;
  Eigen::Vector2d Plan(double i, double j) const { return {min_x + i * px, max_y - j * px}; }
};

// The share of the deck's area that the mosaic covers (every other pixel).
double SurfaceCoverage(const cv::Mat& rgba, const SurfaceGrid& g, const PlanToDeck& to_deck,
                       const sim::World& world, double deck_area_m2) {
  const sim::DeckConfig& deck = world.deck();
  size_t on_deck = 0;
  for (int j = 0; j < rgba.rows; j += 2) {
    for (int i = 0; i < rgba.cols; i += 2) {
      if (rgba.at<cv::Vec4b>(j, i)[3] == 0) continue;
      const Eigen::Vector2d p = g.Plan(i + 0.5, j + 0.5);
      const Eigen::Vector2d d = DeckPoint(to_deck, world.surface(), p.x(), p.y());
      on_deck += d.x() >= 0.0 && d.x() <= deck.length_m && std::abs(d.y()) <= 0.5 * deck.width_m;
    }
  }
  return on_deck * 4.0 * g.px * g.px / deck_area_m2;
}

// The true orthophoto's grey over the tile of t x t pixels at (tx, ty),
// kTruthSamples^2 samples a pixel.
cv::Mat TrueTile(const sim::World& world, const PlanToDeck& to_deck, const SurfaceGrid& g, int tx,
                 int ty, int t) {
  const int q = kTruthSamples;
  std::vector<float> xs, ys, truth;
  xs.reserve(static_cast<size_t>(t) * t * q * q);
  ys.reserve(xs.capacity());
  for (int j = 0; j < t; ++j) {
    for (int i = 0; i < t; ++i) {
      for (int b = 0; b < q; ++b) {
        for (int a = 0; a < q; ++a) {
          const Eigen::Vector2d p = g.Plan(tx + i + (a + 0.5) / q, ty + j + (b + 0.5) / q);
          const Eigen::Vector2d d = DeckPoint(to_deck, world.surface(), p.x(), p.y());
          xs.push_back(static_cast<float>(d.x()));
          ys.push_back(static_cast<float>(d.y()));
        }
      }
    }
  }
  TrueGrey(world, xs, ys, &truth);
  cv::Mat out(t, t, CV_64F);
  for (int j = 0; j < t; ++j)
    for (int i = 0; i < t; ++i) out.at<double>(j, i) = truth[static_cast<size_t>(j) * t + i];
  return out;
}

// The mosaic's tiles against the true orthophoto.
json ScoreSurface(const fs::path& map_dir, const json& map, const PlanToDeck& to_deck,
                  const sim::World& world, double deck_area_m2) {
  json m;
  const json& s = map["surface"];
  const cv::Mat rgba =
      cv::imread((map_dir / s["png"].get<std::string>()).string(), cv::IMREAD_UNCHANGED);
  if (rgba.empty() || rgba.channels() != 4) return m;
  const SurfaceGrid g{s["px_m"].get<double>(), map["extent_m"]["min_x"].get<double>(),
                      map["extent_m"]["max_y"].get<double>()};
  const double px = g.px;
  const sim::DeckConfig& deck = world.deck();
  cv::Mat grey;
  cv::cvtColor(rgba, grey, cv::COLOR_BGRA2GRAY);
  m["map_surface_coverage"] = SurfaceCoverage(rgba, g, to_deck, world, deck_area_m2);
  // Tiles.
  const int t = kScoreTilePx;
  std::vector<double> shift;
  int scored = 0;
  Eigen::Vector2d mean_shift = Eigen::Vector2d::Zero();
  cv::Mat window;
  cv::createHanningWindow(window, cv::Size(t, t), CV_64F);
  for (int ty = 0; ty + t <= rgba.rows; ty += t) {
    for (int tx = 0; tx + t <= rgba.cols; tx += t) {
      int covered = 0;
      for (int j = 0; j < t; ++j)
        for (int i = 0; i < t; ++i) covered += rgba.at<cv::Vec4b>(ty + j, tx + i)[3] != 0;
      if (covered < kTileCoveredShare * t * t) continue;
      const Eigen::Vector2d c = g.Plan(tx + 0.5 * t, ty + 0.5 * t);
      const Eigen::Vector2d centre = DeckPoint(to_deck, world.surface(), c.x(), c.y());
      if (centre.x() < 0.0 || centre.x() > deck.length_m ||
          std::abs(centre.y()) > 0.5 * deck.width_m)
        continue;
      ++scored;
      cv::Mat a = TrueTile(world, to_deck, g, tx, ty, t), b;
      grey(cv::Rect(tx, ty, t, t)).convertTo(b, CV_64F);
      cv::GaussianBlur(a, a, cv::Size(0, 0), 1.0);
      cv::GaussianBlur(b, b, cv::Size(0, 0), 1.0);
      double response = 0.0;
      const cv::Point2d d = cv::phaseCorrelate(a, b, window, &response);
      if (response < kMinPhaseResponse || std::hypot(d.x, d.y) > 0.25 * t) continue;
      // Columns run along +x, rows along -y.
      const Eigen::Vector2d in_plan(d.x * px, -d.y * px);
      shift.push_back(in_plan.norm());
      mean_shift += in_plan;
    }
  }
  m["map_mosaic_tiles"] = scored;
  m["map_mosaic_tiles_matched"] =
      scored > 0 ? json(static_cast<double>(shift.size()) / scored) : json(nullptr);
  m["map_mosaic_shift_m"] = SummaryJson(shift);
  if (!shift.empty()) {
    mean_shift /= static_cast<double>(shift.size());
    const Eigen::Vector3d in_deck =
        to_deck.r * Eigen::Vector3d(mean_shift.x(), mean_shift.y(), 0.0);
    m["map_mosaic_mean_shift_m"] = {{"x", in_deck.x()}, {"y", in_deck.y()}};
  }
  return m;
}

struct Pick {
  int lane;
  Eigen::Vector2d xy;  // deck frame
  double depth_m;
};

// rebar_picks.csv, each pick in the deck frame.
Expected<std::vector<Pick>> ReadPicks(const fs::path& path, const PlanToDeck& to_deck) {
  Expected<core::CsvTable> t = core::CsvTable::Read(path, {"lane", "x_m", "y_m", "depth_m"});
  if (!t.ok()) return t.status();
  std::vector<Pick> picks;
  for (size_t r = 0; r < t->rows(); ++r) {
    Expected<long long> lane = t->Integer(r, "lane");
    Expected<double> x = t->Double(r, "x_m"), y = t->Double(r, "y_m"), d = t->Double(r, "depth_m");
    if (!lane.ok()) return lane.status();
    for (const Expected<double>* v : {&x, &y, &d})
      if (!v->ok()) return v->status();
    picks.push_back(
        {static_cast<int>(*lane), (to_deck * Eigen::Vector3d(*x, *y, 0.0)).head<2>(), *d});
  }
  return picks;
}

// The top mat's transverse bars (the shallowest across the deck).
std::vector<const sim::RebarBar*> TopMatBars(const sim::World& world) {
  double top = std::numeric_limits<double>::infinity();
  for (const sim::RebarBar& b : world.rebar())
    if (!b.along_x) top = std::min(top, b.top_depth_m);
  std::vector<const sim::RebarBar*> bars;
  for (const sim::RebarBar& b : world.rebar())
    if (!b.along_x && b.top_depth_m <= top + 1e-9) bars.push_back(&b);
  return bars;
}

// The bars a lane (its path in D) crosses clear of its ends and the plates.
std::vector<size_t> BarsUnderLane(const std::vector<Eigen::Vector2d>& path,
                                  const std::vector<const sim::RebarBar*>& bars,
                                  const sim::World& world) {
  double lo = 1e300, hi = -1e300;
  for (const Eigen::Vector2d& p : path) {
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
  }
  const auto hidden = [&](const Eigen::Vector2d& xy) {
    for (const sim::Plate& p : world.plates()) {
      const Eigen::Vector2d uv = p.ToPlate(xy).cwiseAbs();
      if (uv.x() <= 0.5 * p.length_m + kHiddenNearPlateM &&
          uv.y() <= 0.5 * p.width_m + kHiddenNearPlateM)
        return true;
    }
    return false;
  };
  std::vector<size_t> under;
  for (size_t b = 0; b < bars.size(); ++b) {
    const double x = bars[b]->offset_m;
    if (x < lo + kLaneEndM || x > hi - kLaneEndM) continue;
    // The lane's y where it crosses x: the path's nearest vertex.
    const auto at = std::min_element(path.begin(), path.end(), [&](const auto& p, const auto& q) {
      return std::abs(p.x() - x) < std::abs(q.x() - x);
    });
    if (!hidden({x, at->y()})) under.push_back(b);
  }
  return under;
}

// The picks against the top mat's transverse bars under each lane.
Expected<json> ScorePicks(const fs::path& map_dir, const json& map, const PlanToDeck& to_deck,
                          const sim::World& world) {
  json m;
  const Expected<std::vector<Pick>> read = ReadPicks(map_dir / "rebar_picks.csv", to_deck);
  if (!read.ok()) return read.status();
  const std::vector<Pick>& picks = *read;
  const std::vector<const sim::RebarBar*> bars = TopMatBars(world);
  std::vector<double> along, depth;
  int expected = 0, found = 0, spurious = 0;
  const json& lanes = map["lanes"];
  for (size_t l = 0; l < lanes.size(); ++l) {
    std::vector<Eigen::Vector2d> path;
    for (const json& p : lanes[l]["xy_m"])
      path.push_back(
          (to_deck * Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), 0.0)).head<2>());
    if (path.size() < 2) continue;
    const std::vector<size_t> under = BarsUnderLane(path, bars, world);
    std::map<size_t, double> best;  // bar -> its nearest pick's |error|
    expected += static_cast<int>(under.size());
    std::vector<int> owner(bars.size(), -1);
    for (size_t k = 0; k < picks.size(); ++k) {
      if (picks[k].lane != static_cast<int>(l)) continue;
      size_t nearest = 0;
      double dx = 1e300;
      for (size_t b = 0; b < bars.size(); ++b) {
        const double d = picks[k].xy.x() - bars[b]->offset_m;
        if (std::abs(d) < std::abs(dx)) {
          dx = d;
          nearest = b;
        }
      }
      if (std::abs(dx) > kPickMatchM || (best.count(nearest) && best[nearest] <= std::abs(dx))) {
        ++spurious;
        continue;
      }
      if (best.count(nearest)) ++spurious;  // the farther pick of two on one bar
      best[nearest] = std::abs(dx);
      owner[nearest] = static_cast<int>(k);
    }
    for (size_t b : under) found += owner[b] >= 0;
    for (const auto& [b, e] : best) {
      along.push_back(e);
      depth.push_back(std::abs(picks[owner[b]].depth_m - bars[b]->top_depth_m));
    }
  }
  m["map_picks"] = picks.size();
  m["map_pick_along_error_m"] = SummaryJson(along);
  m["map_pick_depth_error_m"] = SummaryJson(depth);
  m["map_bars_expected"] = expected;
  m["map_bars_found"] = expected > 0 ? json(static_cast<double>(found) / expected) : json(nullptr);
  m["map_spurious_picks"] =
      picks.empty() ? json(nullptr) : json(static_cast<double>(spurious) / picks.size());
  return m;
}

// The GPR plan's coverage of the deck's area, and the median share of its
// width covered at the stations along the deck the lanes reach.
json ScoreGprCoverage(const fs::path& map_dir, const json& map, const PlanToDeck& to_deck,
                      const sim::World& world, double deck_area_m2) {
  json m;
  const json& g = map["gpr_slice"];
  const cv::Mat rgba =
      cv::imread((map_dir / g["png"].get<std::string>()).string(), cv::IMREAD_UNCHANGED);
  if (rgba.empty() || rgba.channels() != 4) return m;
  const double cell = g["cell_m"].get<double>();
  const double min_x = map["extent_m"]["min_x"].get<double>(),
               max_y = map["extent_m"]["max_y"].get<double>();
  const sim::DeckConfig& deck = world.deck();
  const int stations = std::max(1, static_cast<int>(std::ceil(deck.length_m / kStationM)));
  std::vector<double> width(stations, 0.0);
  size_t on_deck = 0;
  for (int j = 0; j < rgba.rows; ++j) {
    for (int i = 0; i < rgba.cols; ++i) {
      if (rgba.at<cv::Vec4b>(j, i)[3] == 0) continue;
      const Eigen::Vector2d d =
          DeckPoint(to_deck, world.surface(), min_x + (i + 0.5) * cell, max_y - (j + 0.5) * cell);
      if (d.x() < 0.0 || d.x() >= deck.length_m || std::abs(d.y()) > 0.5 * deck.width_m) continue;
      ++on_deck;
      width[static_cast<int>(d.x() / kStationM)] += cell * cell / kStationM;
    }
  }
  m["map_gpr_coverage"] = on_deck * cell * cell / deck_area_m2;
  std::vector<double> share;
  for (double w : width)
    if (w > 0.0) share.push_back(std::min(1.0, w / deck.width_m));
  if (!share.empty()) {
    m["map_gpr_width_share"] = core::Median(share);
  }
  return m;
}

}  // namespace

Expected<json> ScorePlans(const fs::path& run_dir) {
  const fs::path map_dir = run_dir / "map", truth_dir = run_dir / "truth";
  if (!fs::exists(truth_dir / "gpr_scans.csv") || !fs::exists(run_dir / "scenario.resolved.yaml"))
    return Status::Error(
        run_dir.string() +
        ": no truth (truth/ and scenario.resolved.yaml): the plans cannot be scored");
  Expected<json> map = ReadJsonFile(map_dir / "map.json");
  if (!map.ok()) return map.status();
  Expected<sim::Scenario> scenario =
      sim::LoadScenario((run_dir / "scenario.resolved.yaml").string(), {});
  if (!scenario.ok()) return scenario.status();
  const sim::World world(*scenario);
  std::vector<Eigen::Vector3d> a, b;
  TS_RETURN_IF_ERROR(MatchScans(run_dir / "fused", truth_dir, &a, &b));
  if (a.size() < 3)
    return Status::Error((run_dir / "fused" / "gpr_scans.csv").string() +
                         ": fewer than three posed scans to align on");
  const core::Sim3d deck_from_w = core::AlignUmeyama(a, b, false);
  const json& f = (*map)["frame"];
  Eigen::Matrix3d w_r;
  w_r.col(0) = Vec(f["x_axis_in_w"]);
  w_r.col(1) = Vec(f["y_axis_in_w"]);
  w_r.col(2) = Vec(f["z_axis_in_w"]);
  const Eigen::Matrix3d deck_r = deck_from_w.rigid.rotation.toRotationMatrix();
  const PlanToDeck to_deck{deck_r * w_r,
                           deck_r * Vec(f["origin_in_w_m"]) + deck_from_w.rigid.translation};
  const double area = world.deck().length_m * world.deck().width_m;
  json m;
  if (!(*map)["surface"].is_null()) m.update(ScoreSurface(map_dir, *map, to_deck, world, area));
  Expected<json> picks = ScorePicks(map_dir, *map, to_deck, world);
  if (!picks.ok()) return picks.status();
  m.update(*picks);
  m.update(ScoreGprCoverage(map_dir, *map, to_deck, world, area));
  return m;
}

double PlanScore(const json& scores, const char* key, const char* stat) {
  if (!scores.contains(key)) return std::nan("");
  const json& v = stat != nullptr && scores[key].is_object() && scores[key].contains(stat)
                      ? scores[key][stat]
                      : scores[key];
  return v.is_number() ? v.get<double>() : std::nan("");
}

}  // namespace trisense::eval
