#include "eval/report/report.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/io/file_util.h"
#include "core/io/image.h"
#include "eval/json_file/json_file.h"
#include "eval/report/chart.h"
#include "eval/report/plan_section.h"
#include "eval/report/study_figures.h"
#include "eval/stats/quantile.h"
#include "eval/study/montecarlo.h"
#include "eval/study/summary.h"
#include "eval/study/trial_log.h"

namespace trisense::eval {

std::string_view UplotJs();  // report_assets.cc, generated from npm's uplot
std::string_view UplotCss();

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string Num(double v, int digits = 4) {
  if (std::isinf(v)) return "inf";
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

double Field(const json& m, const char* key) {
  return m.contains(key) && m[key].is_number() ? m[key].get<double>() : std::nan("");
}

// A page under construction: its body, and the figures written beside it.
class Page {
 public:
  explicit Page(fs::path dir) : dir_(std::move(dir)) {}
  void Html(const std::string& html) { body_ += html; }
  void Heading(const std::string& text) { body_ += "<h2>" + Escape(text) + "</h2>\n"; }
  Status Figure(const std::string& file, const core::ImageRgb8& image, const std::string& caption) {
    TS_RETURN_IF_ERROR(core::WritePng(dir_ / file, image));
    body_ += "<figure><img src=\"" + file + "\" alt=\"" + Escape(caption) + "\"><figcaption>" +
             Escape(caption) + "</figcaption></figure>\n";
    return Status::Ok();
  }
  // An interactive uPlot chart: x and named y series (null where missing).
  void Interactive(const std::string& title, const std::string& x_label,
                   const std::vector<double>& x, const std::vector<std::string>& names,
                   const std::vector<std::vector<double>>& ys, bool points) {
    const std::string id = "chart" + std::to_string(charts_++);
    json data = json::array();
    data.push_back(x);
    for (const auto& y : ys) {
      json col = json::array();
      for (double v : y) col.push_back(std::isfinite(v) ? json(v) : json(nullptr));
      data.push_back(col);
    }
    json series = json::array({{{"label", x_label}}});
    const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e"};
    for (size_t i = 0; i < names.size(); ++i)
      series.push_back({{"label", names[i]}, {"stroke", colors[i % 4]}, {"width", points ? 0 : 2}});
    body_ +=
        "<h3>" + Escape(title) + "</h3><div id=\"" + id + "\"></div>\n<script>(function(){" +
        "const s=" + series.dump() + ";" +
        (points ? "s.slice(1).forEach(x=>{x.points={show:true,size:6,fill:x.stroke};});" : "") +
        "new uPlot({width:900,height:320,series:s,scales:{x:{time:false}}}," + data.dump() +
        ",document.getElementById('" + id + "'));})();</script>\n";
  }
  Status Write(const std::string& title) {
    TS_RETURN_IF_ERROR(core::WriteTextFile(dir_ / "uplot.min.css", std::string(UplotCss())));
    TS_RETURN_IF_ERROR(core::WriteTextFile(dir_ / "uplot.iife.min.js", std::string(UplotJs())));
    const std::string html =
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" +
        Escape(title) +
        "</title>\n<link rel=\"stylesheet\" href=\"uplot.min.css\">\n"
        "<script src=\"uplot.iife.min.js\"></script>\n<style>body{font-family:sans-serif;"
        "max-width:1040px;margin:1em auto;color:#222}table{border-collapse:collapse;margin:.5em 0}"
        "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#f3f3f3}"
        "td:first-child,th:first-child{text-align:left}figure{margin:1em 0}img{max-width:100%}"
        "figcaption{color:#555;font-size:90%}code{background:#f3f3f3}</style>\n</"
        "head><body>\n<h1>" +
        Escape(title) + "</h1>\n" + body_ + "</body></html>\n";
    return core::WriteTextFile(dir_ / "index.html", html);
  }

 private:
  fs::path dir_;
  std::string body_;
  int charts_ = 0;
};

// The trajectory, the radargram and the scan errors of one run folder.
Status RunFigures(Page& page, const fs::path& run, const std::string& prefix) {
  std::vector<std::pair<double, double>> scan_error;
  const Expected<core::ImageRgb8> top = TrajectoryFigure(run, &scan_error);
  if (top.ok())
    TS_RETURN_IF_ERROR(
        page.Figure(prefix + "trajectory.png", *top,
                    "Top view: truth, VO (Sim(3) aligned), fused GPR (SE(3) aligned)"));
  const Expected<core::ImageRgb8> radargram = RadargramFigure(run);
  if (radargram.ok())
    TS_RETURN_IF_ERROR(page.Figure(prefix + "radargram.png", *radargram,
                                   "The radargram (time zero, dewow, background removal, t gain) "
                                   "with the fused TSSMs"));
  // The viewer's world view, rendered headless, when `trisense view` has run.
  if (fs::exists(run / "viewer" / "world.png")) {
    const Expected<core::ImageRgb8> world = core::ReadPng(run / "viewer" / "world.png");
    if (!world.ok()) return world.status();
    TS_RETURN_IF_ERROR(
        page.Figure(prefix + "world.png", *world,
                    "World view (trisense view, OSMesa): fused camera (blue) and GPR "
                    "(orange) tracks, map, plates, the radargram curtain, the truth "
                    "(green)"));
  }
  if (!scan_error.empty()) {
    std::vector<double> l, e;
    for (size_t i = 0; i < scan_error.size(); i += std::max<size_t>(1, scan_error.size() / 2000)) {
      l.push_back(scan_error[i].first);
      e.push_back(100.0 * scan_error[i].second);
    }
    page.Interactive("Georeferenced GPR scans: position error along the survey", "encoder (m)", l,
                     {"error (cm)"}, {e}, false);
  }
  return Status::Ok();
}

std::string TableOne(const json& m) {
  std::string h = "<table><tr><th></th><th>e_tri</th><th>e_wheel</th><th>e_max</th></tr>\n";
  h += "<tr><td>paper, error (m)</td><td>0.0310</td><td>0.0745</td><td>0.0816</td></tr>\n";
  h += "<tr><td>paper, accuracy (%)</td><td>0.76</td><td>1.83</td><td>2.00</td></tr>\n";
  h += "<tr><td>this run, error (m)</td><td>" + Num(Field(m, "e_tri_m")) + "</td><td>" +
       Num(Field(m, "e_wheel_m")) + "</td><td>" + Num(Field(m, "e_max_m")) + "</td></tr>\n";
  h += "<tr><td>this run, accuracy (%)</td><td>" + Num(Field(m, "e_tri_pct"), 3) + "</td><td>" +
       Num(Field(m, "e_wheel_pct"), 3) + "</td><td>" + Num(Field(m, "e_max_pct"), 3) +
       "</td></tr></table>\n";
  return h;
}

Expected<fs::path> RunReport(const fs::path& run) {
  Expected<json> read = ReadJsonFile(run / "metrics.json");
  if (!read.ok()) return read.status();
  const json& m = *read;
  const fs::path dir = run / "report";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir.string() + ": cannot create folder: " + ec.message());
  Page page(dir);
  page.Html("<p>Run <code>" + Escape(run.string()) + "</code>: status <b>" +
            Escape(m.value("status", std::string("?"))) + "</b>" +
            (m.value("reason", std::string()).empty()
                 ? ""
                 : " (" + Escape(m["reason"].get<std::string>()) + ")") +
            "; d_gt = " + Num(Field(m, "d_gt_m")) + " m over the first pass.</p>\n");
  page.Heading("Table I: the paper's figures and this run's");
  page.Html(TableOne(m));
  if (m.contains("e_tri_pct_by_stage") && m["e_tri_pct_by_stage"].is_object()) {
    page.Heading("e_tri by fusion stage");
    std::string h = "<table><tr><th>stage</th><th>e_tri_pct</th></tr>";
    h += "<tr><td>wheel alone (e_wheel_pct)</td><td>" + Num(Field(m, "e_wheel_pct"), 3) +
         "</td></tr>";
    for (const auto& [stage, v] : m["e_tri_pct_by_stage"].items())
      h += "<tr><td>" + Escape(stage) + "</td><td>" +
           Num(v.is_number() ? v.get<double>() : std::nan(""), 3) + "</td></tr>";
    page.Html(h + "</table>\n");
    std::vector<std::string> labels = {"wheel alone"};
    std::vector<double> values = {Field(m, "e_wheel_pct")};
    for (const auto& [stage, v] : m["e_tri_pct_by_stage"].items()) {
      labels.push_back(stage);
      values.push_back(v.is_number() ? v.get<double>() : 0.0);
    }
    Chart chart("e_tri by fusion stage", "error (% of d_gt)", "");
    chart.SetBars(labels, values, PaletteColor(0));
    TS_RETURN_IF_ERROR(page.Figure("stages.png", chart.Render(900, 120 + 40 * labels.size()),
                                   "e_tri_pct after each stage, the wheel's beside them"));
  }
  page.Heading("Trajectory and radargram");
  TS_RETURN_IF_ERROR(RunFigures(page, run, ""));
  const Expected<std::string> plans = PlanSection(run, dir);
  if (!plans.ok()) return plans.status();
  if (!plans->empty()) {
    page.Heading("Deck plans");
    page.Html(*plans);
  }
  TS_RETURN_IF_ERROR(page.Write("trisense run report"));
  return dir / "index.html";
}

// The study's summary per cell, as a table.
std::string CellTable(const json& summary) {
  std::string t =
      "<table><tr><th>cell</th><th>trials</th><th>success</th><th>median e_tri_pct</th>"
      "<th>p95 e_tri_pct</th><th>median e_wheel_pct</th><th>p95 e_wheel_pct</th>"
      "<th>median ATE GPR (m)</th></tr>\n";
  for (const json& c : summary["cells"]) {
    const auto stat = [&](const char* metric, const char* s) {
      return c["metrics"].contains(metric) ? Num(ReadSummaryNumber(c["metrics"][metric][s]))
                                           : std::string("-");
    };
    t += "<tr><td>" + Escape(c["label"].get<std::string>()) + "</td><td>" +
         std::to_string(c["trials"].get<int>()) + "</td><td>" +
         Num(ReadSummaryNumber(c["success_rate"])) + "</td><td>" + stat("e_tri_pct", "median") +
         "</td><td>" + stat("e_tri_pct", "p95") + "</td><td>" + stat("e_wheel_pct", "median") +
         "</td><td>" + stat("e_wheel_pct", "p95") + "</td><td>" + stat("ate_gpr_m.rmse", "median") +
         "</td></tr>\n";
  }
  return t + "</table>\n";
}

// A representative trial: the median e_tri_pct of the first cell's ok
// trials, its Table I and figures (nothing when no trial of it is ok).
Status RepresentativeTrial(Page& page, const fs::path& study_dir,
                           const std::vector<TrialRecord>& records) {
  std::vector<const TrialRecord*> ok;
  for (const TrialRecord& r : records) {
    if (r.status == "ok" && r.cell == 0) ok.push_back(&r);
  }
  std::sort(ok.begin(), ok.end(), [](const TrialRecord* a, const TrialRecord* b) {
    return a->metrics.value("e_tri_pct", kInf) < b->metrics.value("e_tri_pct", kInf);
  });
  if (ok.empty()) return Status::Ok();
  const TrialRecord& median = *ok[ok.size() / 2];
  page.Heading("A representative trial: " + std::to_string(median.trial) + " (seed " +
               std::to_string(median.seed) + ", the median e_tri_pct of the first cell)");
  page.Html(TableOne(median.metrics));
  return RunFigures(page, TrialDir(study_dir, median.trial), "trial_");
}

Expected<fs::path> StudyReport(const fs::path& study_dir) {
  Expected<json> study = ReadStudyJson(study_dir);
  if (!study.ok()) return study.status();
  Expected<TrialLog> log = ReadTrialLog(study_dir / "trials.jsonl");
  if (!log.ok()) return log.status();
  std::vector<TrialRecord>& records = log->records;
  std::sort(records.begin(), records.end(),
            [](const TrialRecord& a, const TrialRecord& b) { return a.trial < b.trial; });
  const std::vector<std::string> labels = (*study)["cells"].get<std::vector<std::string>>();
  const json summary = BuildSummary(records, labels, (*study)["trials_total"].get<int>());
  const fs::path dir = study_dir / "report";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir.string() + ": cannot create folder: " + ec.message());
  Page page(dir);
  page.Html("<p><code>" + Escape((*study).value("command", std::string())) + "</code></p>\n<p>" +
            std::to_string(summary["trials"].get<int>()) + " of " +
            std::to_string(summary["trials_planned"].get<int>()) + " trials finished, " +
            std::to_string(summary["failed"].get<int>()) + " failed (success rate " +
            Num(ReadSummaryNumber(summary["success_rate"])) +
            "). A failed trial's error counts as +inf in every statistic.</p>\n");
  page.Heading("Summary per cell");
  page.Html(CellTable(summary));
  page.Heading("Errors");
  TS_RETURN_IF_ERROR(page.Figure("errors.png", ErrorDistributionFigure(records),
                                 "Distribution of e_tri_pct (fused) against e_wheel_pct (wheel)"));
  std::vector<double> index, tri, wheel;
  for (const TrialRecord& r : records) {
    index.push_back(r.trial);
    tri.push_back(r.metrics.value("e_tri_pct", kInf));
    wheel.push_back(r.metrics.value("e_wheel_pct", kInf));
  }
  page.Interactive("Per trial (failed trials have no e_tri point)", "trial", index,
                   {"e_tri_pct", "e_wheel_pct"}, {tri, wheel}, true);
  std::vector<std::string> keys;
  for (const json& s : (*study)["identity"]["sweep"]) keys.push_back(s["key"].get<std::string>());
  for (const json& v : (*study)["identity"]["vary"]) keys.push_back(v["key"].get<std::string>());
  if (!keys.empty()) page.Heading("Against each swept or varied key");
  for (const std::string& key : keys) {
    TS_RETURN_IF_ERROR(page.Figure("error_vs_" + key + ".png", KeyFigure(records, key, false),
                                   "e_tri_pct against " + key));
    TS_RETURN_IF_ERROR(page.Figure("success_vs_" + key + ".png", KeyFigure(records, key, true),
                                   "Success rate against " + key));
  }
  page.Heading("Outcomes");
  TS_RETURN_IF_ERROR(page.Figure("outcomes.png", OutcomeFigure(records),
                                 "Trials by outcome: ok, and each failure reason"));
  TS_RETURN_IF_ERROR(RepresentativeTrial(page, study_dir, records));
  TS_RETURN_IF_ERROR(page.Write("trisense study report"));
  return dir / "index.html";
}

}  // namespace

Expected<fs::path> WriteReport(const fs::path& dir) {
  if (fs::exists(dir / "study.json")) return StudyReport(dir);
  if (fs::exists(dir / "metrics.json")) return RunReport(dir);
  return Status::Error(dir.string() +
                       ": neither a study folder (study.json) nor a run folder (metrics.json)");
}

}  // namespace trisense::eval
