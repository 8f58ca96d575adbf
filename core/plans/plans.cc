#include "core/plans/plans.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/fusion/fused_outputs.h"
#include "core/gpr/display_chain.h"
#include "core/io/camera_dataset.h"
#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/file_util.h"
#include "core/io/ply.h"
#include "core/io/rig.h"
#include "core/io/tum.h"
#include "core/plans/geotiff.h"
#include "core/plans/gpr_plan.h"
#include "core/plans/height_field.h"
#include "core/plans/orthomosaic.h"
#include "core/plans/plan_frame.h"
#include "core/stats/order_statistics.h"

namespace trisense::core {

namespace fs = std::filesystem;

namespace {

// The height field's cell, and how far a map point may sit off the scans'
// median height and still count as the deck (a point on a kerb does not).
constexpr double kHeightCellM = 0.1;
constexpr double kDeckBandM = 0.3;
// No pick within this of a plate's outline: its edges ring in the radargram.
constexpr double kPlateMarginM = 0.1;
// The lanes' polylines in map.json: a vertex every this much travel.
constexpr double kLaneVertexStepM = 0.1;

Eigen::Vector3d ToPlan(const PlanFrame& plan, const Eigen::Vector3d& w) {
  return plan.plan_from_world * w;
}

// The deck's surface: the posed scans (the antenna rides on it) and the
// trusted map points near their height.
HeightField DeckOf(const std::vector<FusedScan>& scans, const std::vector<Eigen::Vector3d>& points,
                   const PlanFrame& plan, const PlanExtent& extent) {
  std::vector<Eigen::Vector3d> in_plan;
  for (const FusedScan& s : scans)
    if (s.scan.posed) in_plan.push_back(ToPlan(plan, s.scan.world_from_gpr.translation));
  std::vector<double> z;
  for (const Eigen::Vector3d& p : in_plan) z.push_back(p.z());
  const double median = Median(z);
  for (const Eigen::Vector3d& w : points) {
    const Eigen::Vector3d p = ToPlan(plan, w);
    if (std::abs(p.z() - median) < kDeckBandM) in_plan.push_back(p);
  }
  return HeightField(in_plan, extent, kHeightCellM);
}

void Grow(PlanExtent& e, const Eigen::Vector2d& p, double r) {
  e.min_x = std::min(e.min_x, p.x() - r);
  e.max_x = std::max(e.max_x, p.x() + r);
  e.min_y = std::min(e.min_y, p.y() - r);
  e.max_y = std::max(e.max_y, p.y() + r);
}

PlanExtent Snap(PlanExtent e, double px_m) {
  e.min_x = std::floor(e.min_x / px_m) * px_m;
  e.min_y = std::floor(e.min_y / px_m) * px_m;
  e.max_x = std::ceil(e.max_x / px_m) * px_m;
  e.max_y = std::ceil(e.max_y / px_m) * px_m;
  return e;
}

// RGBA PNG: the plan's colours, transparent where it has none.
Status WritePlanPng(const fs::path& path, const cv::Mat& bgr,
                    const std::vector<std::uint8_t>& covered) {
  cv::Mat bgra;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  for (int j = 0; j < bgra.rows; ++j)
    for (int i = 0; i < bgra.cols; ++i)
      bgra.at<cv::Vec4b>(j, i)[3] = covered[static_cast<size_t>(j) * bgra.cols + i] ? 255 : 0;
  if (!cv::imwrite(path.string(), bgra)) return Status::Error(path.string() + ": cannot write it");
  return Status::Ok();
}

Status WriteSurface(const fs::path& dir, const Mosaic& m, const PlanRaster& raster) {
  PlanRaster r = raster;
  r.description = "trisense orthomosaic of the deck surface, plan frame P (map.json)";
  TS_RETURN_IF_ERROR(WriteGeoTiffRgb(dir / "surface.tif", r, m.image.data, m.covered));
  cv::Mat rgb(m.image.height, m.image.width, CV_8UC3,
              const_cast<std::uint8_t*>(m.image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return WritePlanPng(dir / "surface.png", bgr, m.covered);
}

// The slice's energy as amplitude (its square root), on the inferno colour
// map from 0 to the 99th percentile.
Status WriteSlice(const fs::path& dir, const GprPlan& g) {
  PlanRaster r;
  r.width = g.width;
  r.height = g.height;
  r.min_x_m = g.extent.min_x;
  r.max_y_m = g.extent.max_y;
  r.px_m = g.cell_m;
  r.description = "trisense GPR plan view: migrated energy at the top mat, plan frame P (map.json)";
  TS_RETURN_IF_ERROR(WriteGeoTiffFloat(dir / "gpr_slice.tif", r, g.energy));
  std::vector<float> finite;
  for (float e : g.energy)
    if (std::isfinite(e)) finite.push_back(std::sqrt(e));
  float top = 1.0f;
  if (!finite.empty()) {
    const size_t k = static_cast<size_t>(0.99 * (finite.size() - 1));
    std::nth_element(finite.begin(), finite.begin() + k, finite.end());
    top = std::max(finite[k], 1e-12f);
  }
  cv::Mat grey(g.height, g.width, CV_8UC1);
  std::vector<std::uint8_t> covered(g.energy.size());
  for (size_t k = 0; k < g.energy.size(); ++k) {
    covered[k] = std::isfinite(g.energy[k]) ? 1 : 0;
    grey.data[k] = covered[k] ? static_cast<std::uint8_t>(
                                    std::clamp(255.0f * std::sqrt(g.energy[k]) / top, 0.0f, 255.0f))
                              : 0;
  }
  cv::Mat bgr;
  cv::applyColorMap(grey, bgr, cv::COLORMAP_INFERNO);
  return WritePlanPng(dir / "gpr_slice.png", bgr, covered);
}

Status WritePicks(const fs::path& path, const GprPlan& g, const std::vector<FusedScan>& scans) {
  std::vector<double> l_of(0);
  for (const FusedScan& s : scans) {
    if (s.scan.j >= static_cast<int>(l_of.size())) l_of.resize(s.scan.j + 1, 0.0);
    l_of[s.scan.j] = s.scan.l_m;
  }
  CsvWriter csv({"lane", "scan", "l_m", "x_m", "y_m", "depth_m", "amplitude"});
  for (const RebarPick& p : g.picks) {
    csv.Add(p.lane).Add(p.scan).Add(p.scan < static_cast<int>(l_of.size()) ? l_of[p.scan] : 0.0);
    csv.Add(p.xy.x()).Add(p.xy.y()).Add(p.depth_m).Add(p.amplitude);
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

Status WritePlanPlates(const fs::path& path, const std::vector<FusedPlate>& plates,
                       const PlanFrame& plan) {
  std::vector<std::string> header = {"plate", "visit", "frames"};
  for (int c = 0; c < 4; ++c)
    for (const char* a : {"x", "y"}) header.push_back("c" + std::to_string(c) + "_" + a + "_m");
  CsvWriter csv(header);
  for (const FusedPlate& p : plates) {
    csv.Add(p.plate).Add(p.visit).Add(p.frames);
    for (const Eigen::Vector3d& c : p.corners) {
      const Eigen::Vector3d q = ToPlan(plan, c);
      csv.Add(q.x()).Add(q.y());
    }
    csv.EndRow();
  }
  return WriteTextFile(path, csv.text());
}

// The plates' outlines in P, each side moved out by the margin.
std::vector<std::vector<Eigen::Vector2d>> PlateZones(const std::vector<FusedPlate>& plates,
                                                     const PlanFrame& plan) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const FusedPlate& p : plates) {
    if (p.visit != -1) continue;
    std::vector<Eigen::Vector2d> poly;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const Eigen::Vector3d& c : p.corners) {
      poly.push_back(ToPlan(plan, c).head<2>());
      centre += poly.back() / 4.0;
    }
    // Each side moved out by the margin along the plate's own axes.
    const Eigen::Vector2d u = (poly[1] - poly[0]).normalized(),
                          v = (poly[3] - poly[0]).normalized();
    for (Eigen::Vector2d& c : poly) {
      const Eigen::Vector2d d = c - centre;
      c += kPlateMarginM * ((d.dot(u) >= 0 ? u : -u) + (d.dot(v) >= 0 ? v : -v));
    }
    out.push_back(poly);
  }
  return out;
}

nlohmann::ordered_json Xyz(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::ordered_json MapJson(const PlanFrame& plan, const PlanExtent& extent,
                               const PlansSummary& s, const GprPlan& g,
                               const std::vector<MosaicFrame>& frames,
                               const std::vector<FusedScan>& scans, size_t plates) {
  nlohmann::ordered_json j;
  const Eigen::Matrix3d r = plan.world_from_plan.rotation.toRotationMatrix();
  j["frame"] = {
      {"name", "P"},
      {"about",
       "the deck plan frame: origin at the first posed GPR scan; z the deck's normal (the "
       "antenna's mean up axis); x along the lanes (the scans' principal direction, the first "
       "pass towards +x); y = z x x; metres. Raster rows run from +y down to -y."},
      {"origin_in_w_m", Xyz(plan.world_from_plan.translation)},
      {"x_axis_in_w", Xyz(r.col(0))},
      {"y_axis_in_w", Xyz(r.col(1))},
      {"z_axis_in_w", Xyz(r.col(2))}};
  j["extent_m"] = {{"min_x", extent.min_x},
                   {"max_x", extent.max_x},
                   {"min_y", extent.min_y},
                   {"max_y", extent.max_y}};
  if (s.surface) {
    j["surface"] = {{"tif", "surface.tif"}, {"png", "surface.png"}, {"px_m", s.px_m},
                    {"width", s.width},     {"height", s.height},   {"frames", s.frames}};
  } else {
    j["surface"] = nullptr;
  }
  j["gpr_slice"] = {{"tif", "gpr_slice.tif"},   {"png", "gpr_slice.png"},
                    {"cell_m", g.cell_m},       {"width", g.width},
                    {"height", g.height},       {"top_mat_depth_m", g.top_mat_depth_m},
                    {"migration", "kirchhoff"}, {"picks", g.picks.size()}};
  j["plates"] = plates;
  // The lanes as polylines, and the frames' centres (the viewer's click goes to the nearest).
  nlohmann::ordered_json lanes = nlohmann::ordered_json::array();
  for (const Lane& lane : g.lanes) {
    nlohmann::ordered_json pts = nlohmann::ordered_json::array();
    double next = -1e300;
    const FusedScan* last = nullptr;
    for (const FusedScan& f : scans) {
      if (!f.scan.posed || f.scan.j < lane.first_scan || f.scan.j > lane.last_scan) continue;
      last = &f;
      if (f.scan.l_m < next) continue;
      const Eigen::Vector3d p = ToPlan(plan, f.scan.world_from_gpr.translation);
      pts.push_back({p.x(), p.y()});
      next = f.scan.l_m + kLaneVertexStepM;
    }
    if (last != nullptr) {
      const Eigen::Vector3d p = ToPlan(plan, last->scan.world_from_gpr.translation);
      pts.push_back({p.x(), p.y()});
    }
    lanes.push_back({{"first_scan", lane.first_scan},
                     {"last_scan", lane.last_scan},
                     {"direction", lane.direction > 0 ? "+x" : "-x"},
                     {"xy_m", pts}});
  }
  j["lanes"] = lanes;
  nlohmann::ordered_json fr = nlohmann::ordered_json::array();
  for (const MosaicFrame& f : frames) fr.push_back({f.index, f.centre.x(), f.centre.y()});
  j["frames"] = fr;
  return j;
}

// What the plans are made from: dataset/ and fused/, read and checked.
struct PlanInputs {
  std::vector<FusedScan> scans;
  PlanFrame plan;
  DztFile dzt;
  Bscan radargram;  // the display chain without its gain
  Rig rig;
  std::vector<FusedPlate> plates;
  std::vector<Eigen::Vector3d> points;  // the exported map points
  CameraModel camera;
  std::vector<MosaicFrame> frames;  // the posed frames
  bool images = false;              // the images are on disk or held
};

Expected<PlanInputs> ReadPlanInputs(const fs::path& dataset, const fs::path& fused,
                                    const HeldImages* held) {
  PlanInputs in;
  Expected<std::vector<FusedScan>> scans = ReadGprScans(fused / "gpr_scans.csv");
  if (!scans.ok()) return scans.status();
  in.scans = std::move(*scans);
  Expected<PlanFrame> plan = PlanFrameOf(in.scans);
  if (!plan.ok())
    return Status::Error((fused / "gpr_scans.csv").string() + ": " + plan.status().message());
  in.plan = *plan;
  Expected<DztFile> dzt = ReadDzt(dataset / "gpr" / "line.dzt");
  if (!dzt.ok()) return dzt.status();
  in.dzt = std::move(*dzt);
  // The migration weighs the mats by their own echoes: no time gain.
  DisplayChain chain;
  chain.tpow = 0.0;
  Expected<Bscan> b = ProcessForDisplay(in.dzt, 0, chain);
  if (!b.ok())
    return Status::Error((dataset / "gpr" / "line.dzt").string() + ": " + b.status().message());
  in.radargram = std::move(*b);
  Expected<Rig> rig = ReadRig(dataset / "rig.yaml");
  if (!rig.ok()) return rig.status();
  in.rig = *rig;
  if (fs::exists(fused / "plates.csv")) {
    Expected<std::vector<FusedPlate>> read = ReadPlates(fused / "plates.csv");
    if (!read.ok()) return read.status();
    in.plates = *read;
  }
  if (fs::exists(fused / "landmarks.ply")) {
    Expected<PlyMesh> ply = ReadPly(fused / "landmarks.ply");
    if (!ply.ok()) return ply.status();
    in.points = ply->vertices;
  }
  // The camera: the fusion's refined lens when it wrote one.
  const fs::path calib_path = fs::exists(fused / "camera_calib.yaml")
                                  ? fused / "camera_calib.yaml"
                                  : dataset / "camera" / "calib.yaml";
  Expected<CameraModel> camera = ReadCalib(calib_path);
  if (!camera.ok()) return camera.status();
  in.camera = *camera;
  Expected<std::vector<FrameRecord>> frame_list = ReadFrames(dataset / "camera" / "frames.csv");
  if (!frame_list.ok()) return frame_list.status();
  if (fs::exists(fused / "camera_trajectory.tum")) {
    Expected<std::vector<StampedPose>> track = ReadTum(fused / "camera_trajectory.tum");
    if (!track.ok()) return track.status();
    in.frames = MosaicFrames(*frame_list, *track, in.plan);
  }
  in.images = !frame_list->empty() &&
              ((held != nullptr && held->Find(frame_list->front().file) != nullptr) ||
               fs::exists(dataset / "camera" / frame_list->front().file));
  return in;
}

// The plans' extent (the frames' views and the antenna's footprint along
// the lanes, snapped to both grids) and the deck's heights over it; the
// surface's spacing goes into `s`.
struct PlanGeometry {
  PlanExtent extent;
  HeightField deck;
};
PlanGeometry GeometryOf(const PlanInputs& in, const PlanOptions& options, PlansSummary* s) {
  const double gpr_footprint = GprPlanOptions{}.footprint_half_m;
  PlanExtent extent{1e300, -1e300, 1e300, -1e300};
  for (const FusedScan& f : in.scans)
    if (f.scan.posed)
      Grow(extent, ToPlan(in.plan, f.scan.world_from_gpr.translation).head<2>(), gpr_footprint);
  HeightField deck = DeckOf(in.scans, in.points, in.plan, Snap(extent, kHeightCellM));
  double reach = 0.0;
  if (s->surface) {
    reach = FrameReachM(in.frames, in.camera, deck);
    for (const MosaicFrame& f : in.frames) Grow(extent, f.centre, reach);
    deck = DeckOf(in.scans, in.points, in.plan, Snap(extent, kHeightCellM));
  }
  s->px_m = options.px_m;
  if (!(s->px_m > 0.0)) {
    double h = 0.0;
    if (s->surface) {
      const Eigen::Vector3d corner = in.camera.Unproject({0.0, 0.0});
      h = reach * std::abs(corner.z()) / std::hypot(corner.x(), corner.y());
    }
    s->px_m = DefaultPlanSpacingM(h > 0.0 ? h : 1.0, in.camera.fx);
  }
  return {Snap(extent, std::max(s->px_m, options.gpr_cell_m)), std::move(deck)};
}

}  // namespace

double DefaultPlanSpacingM(double height_m, double fx_px) {
  const double gsd = std::abs(height_m) / std::max(1.0, fx_px);
  return std::max(0.0005, std::round(gsd / 0.0005) * 0.0005);
}

Expected<PlansSummary> MakePlans(const fs::path& dataset, const fs::path& fused,
                                 const fs::path& out, const PlanOptions& options,
                                 const HeldImages* held) {
  Expected<PlanInputs> in = ReadPlanInputs(dataset, fused, held);
  if (!in.ok()) return in.status();
  PlansSummary s;
  s.surface = in->images && !in->frames.empty();
  if (!in->images)
    s.warnings.push_back((dataset / "camera").string() +
                         ": the images were not kept; no surface plan");
  else if (in->frames.empty())
    s.warnings.push_back((fused / "camera_trajectory.tum").string() +
                         ": no posed frame; no surface plan");
  const PlanGeometry geometry = GeometryOf(*in, options, &s);
  const PlanExtent& extent = geometry.extent;

  // Everything goes to a staging folder first, then replaces `out` whole.
  Expected<StagedDir> staged = StagedDir::Create(out);
  if (!staged.ok()) return staged.status();
  const fs::path& part = staged->path();
  if (s.surface) {
    Expected<Mosaic> m = Orthomosaic(dataset / "camera", in->frames, in->camera, geometry.deck,
                                     extent, s.px_m, held);
    if (!m.ok()) return m.status();
    s.width = m->image.width;
    s.height = m->image.height;
    s.frames = static_cast<int>(in->frames.size());
    PlanRaster raster{s.width, s.height, extent.min_x, extent.max_y, s.px_m, ""};
    TS_RETURN_IF_ERROR(WriteSurface(part, *m, raster));
  }
  const double antenna_h = in->rig.gpr_antenna ? in->rig.gpr_antenna->height_m : 0.0;
  const GprPlan g =
      MakeGprPlan(in->radargram, in->scans, in->plan, in->dzt.headers[0].rhf_epsr, antenna_h,
                  extent, options.gpr_cell_m, PlateZones(in->plates, in->plan));
  s.lanes = static_cast<int>(g.lanes.size());
  s.picks = static_cast<int>(g.picks.size());
  s.top_mat_depth_m = g.top_mat_depth_m;
  if (g.lanes.empty())
    s.warnings.push_back(
        "no lane (a metre or more of straight travel along the deck): the GPR plan is empty");
  for (const Status& w :
       {WriteSlice(part, g), WritePicks(part / "rebar_picks.csv", g, in->scans),
        WritePlanPlates(part / "plates.csv", in->plates, in->plan),
        WriteTextFile(
            part / "map.json",
            MapJson(in->plan, extent, s, g, in->frames, in->scans, in->plates.size()).dump(1) +
                "\n")}) {
    TS_RETURN_IF_ERROR(w);
  }
  TS_RETURN_IF_ERROR(staged->Commit());
  return s;
}

}  // namespace trisense::core
