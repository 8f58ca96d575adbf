#include "eval/report/plan_section.h"

#include <cmath>
#include <cstdio>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "eval/json_file/json_file.h"
#include "eval/plan_scores/plan_scores.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

std::string Fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A plan point (x, y in metres) in the SVG's units: x to the right, y down.
std::string At(double x, double y, double max_y) { return Fixed(x, 3) + "," + Fixed(max_y - y, 3); }

// The lanes, the fused plates (their whole outlines) and the picks over the plan.
Expected<std::string> Overlay(const fs::path& map_dir, const json& map) {
  const json& e = map["extent_m"];
  const double min_x = e["min_x"].get<double>(), max_x = e["max_x"].get<double>();
  const double min_y = e["min_y"].get<double>(), max_y = e["max_y"].get<double>();
  std::string svg = "<svg viewBox=\"" + Fixed(min_x, 3) + " 0 " + Fixed(max_x - min_x, 3) + " " +
                    Fixed(max_y - min_y, 3) +
                    "\" preserveAspectRatio=\"none\" style=\"position:absolute;left:0;top:0;"
                    "width:100%;height:100%\">\n";
  svg += "<g class=\"lanes\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"0.02\">";
  for (const json& lane : map["lanes"]) {
    std::string points;
    for (const json& p : lane["xy_m"])
      points += At(p[0].get<double>(), p[1].get<double>(), max_y) + " ";
    svg += "<polyline points=\"" + points + "\"/>";
  }
  svg += "</g>\n<g class=\"plates\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"0.015\">";
  Expected<core::CsvTable> plates =
      core::CsvTable::Read(map_dir / "plates.csv", {"plate", "visit"});
  if (!plates.ok()) return plates.status();
  for (size_t r = 0; r < plates->rows(); ++r) {
    if (*plates->Integer(r, "visit") >= 0) continue;
    std::string points;
    for (int c = 0; c < 4; ++c) {
      const std::string corner = "c" + std::to_string(c);
      Expected<double> x = plates->Double(r, corner + "_x_m"),
                       y = plates->Double(r, corner + "_y_m");
      if (!x.ok()) return x.status();
      if (!y.ok()) return y.status();
      points += At(*x, *y, max_y) + " ";
    }
    svg += "<polygon points=\"" + points + "\"/>";
  }
  svg += "</g>\n<g class=\"picks\" fill=\"#2ca02c\">";
  Expected<core::CsvTable> picks =
      core::CsvTable::Read(map_dir / "rebar_picks.csv", {"x_m", "y_m"});
  if (!picks.ok()) return picks.status();
  for (size_t r = 0; r < picks->rows(); ++r) {
    Expected<double> x = picks->Double(r, "x_m"), y = picks->Double(r, "y_m");
    if (!x.ok()) return x.status();
    if (!y.ok()) return y.status();
    svg += "<circle cx=\"" + Fixed(*x, 3) + "\" cy=\"" + Fixed(max_y - *y, 3) + "\" r=\"0.02\"/>";
  }
  return svg + "</g></svg>\n";
}

// The scores' headline figures, where the truth scored the plans.
std::string ScoresTable(const json& scores) {
  const auto stat = [&](const char* key, const char* s) { return PlanScore(scores, key, s); };
  const auto value = [&](const char* key) { return PlanScore(scores, key); };
  const auto cell = [](double v, double scale, int digits) {
    return std::isfinite(v) ? Fixed(scale * v, digits) : std::string("-");
  };
  std::string h = "<table><tr><th>plan figure</th><th>median</th><th>p95</th></tr>";
  h += "<tr><td>mosaic displacement (mm)</td><td>" +
       cell(stat("map_mosaic_shift_m", "median"), 1000, 1) + "</td><td>" +
       cell(stat("map_mosaic_shift_m", "p95"), 1000, 1) + "</td></tr>";
  h += "<tr><td>rebar picks, along track (mm)</td><td>" +
       cell(stat("map_pick_along_error_m", "median"), 1000, 1) + "</td><td>" +
       cell(stat("map_pick_along_error_m", "p95"), 1000, 1) + "</td></tr>";
  h += "<tr><td>rebar picks, depth (mm)</td><td>" +
       cell(stat("map_pick_depth_error_m", "median"), 1000, 1) + "</td><td>" +
       cell(stat("map_pick_depth_error_m", "p95"), 1000, 1) + "</td></tr></table>\n";
  h += "<table><tr><th>share</th><th>%</th></tr>";
  for (const auto& [key, label] :
       {std::pair{"map_mosaic_tiles_matched", "mosaic tiles matched"},
        std::pair{"map_bars_found", "top-mat bars found under the lanes"},
        std::pair{"map_spurious_picks", "spurious picks"},
        std::pair{"map_surface_coverage", "deck area in the surface plan"},
        std::pair{"map_gpr_coverage", "deck area in the GPR plan"}})
    h += std::string("<tr><td>") + label + "</td><td>" + cell(value(key), 100, 1) + "</td></tr>";
  return h + "</table>\n";
}

}  // namespace

Expected<std::string> PlanSection(const fs::path& run, const fs::path& report_dir) {
  const fs::path map_dir = run / "map";
  if (!fs::exists(map_dir / "map.json")) return std::string();
  Expected<json> read = ReadJsonFile(map_dir / "map.json");
  if (!read.ok()) return read.status();
  const json& map = *read;
  std::string layers;
  for (const auto& [plan, file] :
       {std::pair{"surface", "plan_surface.png"}, std::pair{"gpr_slice", "plan_gpr_slice.png"}}) {
    if (!map.contains(plan) || !map[plan].contains("png")) continue;
    std::error_code ec;
    fs::copy_file(map_dir / map[plan]["png"].get<std::string>(), report_dir / file,
                  fs::copy_options::overwrite_existing, ec);
    if (ec)
      return Status::Error((map_dir / map[plan]["png"].get<std::string>()).string() +
                           ": cannot copy: " + ec.message());
    layers +=
        std::string("<img id=\"plan_") + plan + "\" src=\"" + file + "\" alt=\"" + plan +
        "\" style=\"" +
        (layers.empty() ? "display:block;width:100%"
                        : "position:absolute;left:0;top:0;width:100%;height:100%;opacity:.85") +
        "\">\n";
  }
  if (layers.empty()) return std::string();
  Expected<std::string> overlay = Overlay(map_dir, map);
  if (!overlay.ok()) return overlay.status();
  const json& e = map["extent_m"];
  std::string h = "<p>The deck plans in the plan frame P (" +
                  Fixed(e["max_x"].get<double>() - e["min_x"].get<double>(), 2) + " m &times; " +
                  Fixed(e["max_y"].get<double>() - e["min_y"].get<double>(), 2) +
                  " m; GeoTIFFs in <code>map/</code>): the surface mosaic, the GPR slice at the "
                  "top mat, the rebar picks (green), the fused plates (red) and the lanes "
                  "(blue).</p>\n<p class=\"layers\">";
  for (const auto& [label, selector] :
       {std::pair{"GPR slice", "#plan_gpr_slice"}, std::pair{"picks", ".plan .picks"},
        std::pair{"plates", ".plan .plates"}, std::pair{"lanes", ".plan .lanes"}})
    h += std::string(
             "<label><input type=\"checkbox\" checked onchange=\"document.querySelectorAll('") +
         selector + "').forEach(n=>n.style.display=this.checked?'':'none')\"> " + label +
         "</label> ";
  h += "</p>\n<div class=\"plan\" style=\"position:relative\">\n" + layers + *overlay + "</div>\n";
  if (map.contains("scores")) h += ScoresTable(map["scores"]);
  return h;
}

}  // namespace trisense::eval
