#include "eval/study/summary.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "eval/stats/quantile.h"

namespace trisense::eval {

using json = nlohmann::ordered_json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The figures summary.md shows per cell, when a trial has them.
const char* const kHeadline[] = {
    "e_tri_pct", "e_wheel_pct", "e_max_pct", "e_tri_m", "e_wheel_m", "e_tri_all_m",
    "ate_gpr_m.rmse", "ate_camera_m.rmse", "tssm_error_mm.median", "sync_error_mm.median",
    "tssm_abs_error_mm.median", "gpr_abs_error_m.median", "d_est_z", "d_est_in_95", "gpr_in_95",
    "tssm_missed",
    // the whole map, and the deck plans
    "gpr_abs_error_m.p95", "plate_centre_error_m.median", "map_surface_error_m.median",
    "map_points_beyond_5cm", "map_mosaic_shift_m.p95", "map_mosaic_tiles_matched",
    "map_pick_along_error_m.median", "map_pick_depth_error_m.median", "map_bars_found",
    "map_spurious_picks", "map_gpr_width_share", "wall_s", "rss_mb"};

std::string Fmt(const json& v) {
  const double x = ReadSummaryNumber(v);
  if (std::isinf(x)) return "inf";
  if (std::isnan(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), std::abs(x) >= 100 ? "%.1f" : "%.4g", x);
  return buf;
}

}  // namespace

json SummaryNumber(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (std::isnan(value)) return nullptr;
  return value;
}

double ReadSummaryNumber(const json& value) {
  if (value.is_number()) return value.get<double>();
  if (value == "inf") return kInf;
  if (value == "-inf") return -kInf;
  return std::numeric_limits<double>::quiet_NaN();
}

std::map<std::string, double> FlatMetrics(const TrialRecord& record) {
  std::map<std::string, double> out;
  for (const auto& [key, value] : record.metrics.items()) {
    if (value.is_number()) {
      out[key] = value.get<double>();
    } else if (value.is_object()) {
      for (const auto& [sub, v] : value.items()) {
        if (v.is_number()) out[key + "." + sub] = v.get<double>();
      }
    }
  }
  out["wall_s"] = record.wall_s;
  out["rss_mb"] = record.rss_mb;
  return out;
}

json BuildSummary(const std::vector<TrialRecord>& records,
                  const std::vector<std::string>& cell_labels, int total_trials) {
  // Metric names over the whole study, so that a cell whose every trial
  // failed still has its e_tri (all +inf) for summaries and gates.
  std::map<std::string, bool> names;
  for (const TrialRecord& r : records) {
    for (const auto& [name, v] : FlatMetrics(r)) names[name] = true;
  }
  json cells = json::array();
  int all_ok = 0;
  for (size_t c = 0; c < cell_labels.size(); ++c) {
    std::vector<const TrialRecord*> in_cell;
    for (const TrialRecord& r : records) {
      if (r.cell == static_cast<int>(c)) in_cell.push_back(&r);
    }
    std::vector<std::map<std::string, double>> flat;
    std::map<std::string, int> reasons;
    int ok = 0;
    for (const TrialRecord* r : in_cell) {
      flat.push_back(FlatMetrics(*r));
      if (r->status == "ok") {
        ++ok;
      } else {
        ++reasons[r->reason.empty() ? "(no reason given)" : r->reason];
      }
    }
    all_ok += ok;
    json metrics = json::object();
    for (const auto& [name, unused] : names) {
      if (flat.empty()) break;
      std::vector<double> values;
      for (const auto& f : flat) {
        const auto it = f.find(name);
        values.push_back(it == f.end() ? kInf : it->second);
      }
      const Stats s = Summarize(values);
      metrics[name] = {{"n", s.n},
                       {"min", SummaryNumber(s.min)},
                       {"median", SummaryNumber(s.median)},
                       {"mean", SummaryNumber(s.mean)},
                       {"p95", SummaryNumber(s.p95)},
                       {"max", SummaryNumber(s.max)},
                       {"rmse", SummaryNumber(s.rmse)}};
    }
    json reason_list = json::array();
    for (const auto& [reason, count] : reasons)
      reason_list.push_back({{"reason", reason}, {"count", count}});
    const int n = static_cast<int>(in_cell.size());
    cells.push_back({{"cell", c},
                     {"label", cell_labels[c]},
                     {"trials", n},
                     {"ok", ok},
                     {"failed", n - ok},
                     {"success_rate", n ? SummaryNumber(static_cast<double>(ok) / n) : json()},
                     {"failure_reasons", reason_list},
                     {"metrics", metrics}});
  }
  const int n = static_cast<int>(records.size());
  return {{"trials_planned", total_trials},
          {"trials", n},
          {"ok", all_ok},
          {"failed", n - all_ok},
          {"success_rate", n ? SummaryNumber(static_cast<double>(all_ok) / n) : json()},
          {"cells", cells}};
}

std::string SummaryMarkdown(const json& summary) {
  std::string md = "# Study summary\n\n";
  char line[512];
  std::snprintf(line, sizeof(line),
                "%d of %d trials finished: %d ok, %d failed (success rate %s). Statistics are "
                "over every finished trial; a metric a failed trial lacks counts as +inf.\n\n",
                summary["trials"].get<int>(), summary["trials_planned"].get<int>(),
                summary["ok"].get<int>(), summary["failed"].get<int>(),
                Fmt(summary["success_rate"]).c_str());
  md += line;
  const json& cells = summary["cells"];
  if (cells.size() > 1) {
    md += "| cell | trials | success | median e_tri_pct | p95 e_tri_pct | median e_wheel_pct |\n";
    md += "|---|---|---|---|---|---|\n";
    for (const json& c : cells) {
      const json& m = c["metrics"];
      const auto stat = [&](const char* name, const char* s) {
        return m.contains(name) ? Fmt(m[name][s]) : std::string("-");
      };
      md += "| " + c["label"].get<std::string>() + " | " + std::to_string(c["trials"].get<int>()) +
            " | " + Fmt(c["success_rate"]) + " | " + stat("e_tri_pct", "median") + " | " +
            stat("e_tri_pct", "p95") + " | " + stat("e_wheel_pct", "median") + " |\n";
    }
    md += "\n";
  }
  for (const json& c : cells) {
    md += "## " + c["label"].get<std::string>() + "\n\n";
    std::snprintf(line, sizeof(line), "%d trials, %d ok, %d failed, success rate %s\n\n",
                  c["trials"].get<int>(), c["ok"].get<int>(), c["failed"].get<int>(),
                  Fmt(c["success_rate"]).c_str());
    md += line;
    md += "| metric | median | mean | p95 | max |\n|---|---|---|---|---|\n";
    for (const char* name : kHeadline) {
      if (!c["metrics"].contains(name)) continue;
      const json& s = c["metrics"][name];
      md += std::string("| ") + name + " | " + Fmt(s["median"]) + " | " + Fmt(s["mean"]) + " | " +
            Fmt(s["p95"]) + " | " + Fmt(s["max"]) + " |\n";
    }
    if (!c["failure_reasons"].empty()) {
      md += "\nFailures:\n\n";
      for (const json& r : c["failure_reasons"])
        md += "- " + std::to_string(r["count"].get<int>()) + " × " +
              r["reason"].get<std::string>() + "\n";
    }
    md += "\n";
  }
  return md;
}

}  // namespace trisense::eval
