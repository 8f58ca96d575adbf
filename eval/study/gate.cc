#include "eval/study/gate.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "eval/study/summary.h"

namespace trisense::eval {

using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

const char* const kStats[] = {"min", "median", "mean", "p95", "max", "rmse"};

std::string Number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "none";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Condition(const GateBound& b) {
  return b.name + (b.is_max ? " <= " : " >= ") + Number(b.value);
}

// The summary value a bound names in one cell; false if it names none.
bool Lookup(const json& cell, const std::string& name, double* value) {
  if (name == "success_rate") {
    *value = ReadSummaryNumber(cell["success_rate"]);
    return true;
  }
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos) return false;
  const std::string metric = name.substr(0, dot), stat = name.substr(dot + 1);
  bool known_stat = false;
  for (const char* s : kStats) known_stat |= stat == s;
  if (!known_stat || !cell["metrics"].contains(metric)) return false;
  *value = ReadSummaryNumber(cell["metrics"][metric][stat]);
  return true;
}

}  // namespace

Expected<GateBound> ParseGateBound(const std::string& argument, bool is_max) {
  const std::string option = is_max ? "--max" : "--min";
  const size_t eq = argument.rfind('=');
  if (eq == std::string::npos || eq == 0)
    return Status::Error(option + " " + argument + ": expected metric.stat=value");
  GateBound b{argument.substr(0, eq), is_max, 0.0, option};
  const std::string text = argument.substr(eq + 1);
  char* end = nullptr;
  b.value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(b.value))
    return Status::Error(option + " " + argument + ": '" + text + "' is not a finite number");
  return b;
}

std::vector<GateBound> StudyGateBounds(const json& study) {
  std::vector<GateBound> out;
  for (const json& g : study.value("gates", json::array())) {
    const std::string metric = g["metric"].get<std::string>();
    if (g.contains("max")) out.push_back({metric, true, g["max"].get<double>(), "scenario gates:"});
    if (g.contains("min"))
      out.push_back({metric, false, g["min"].get<double>(), "scenario gates:"});
  }
  return out;
}

Expected<std::vector<GateCase>> EvaluateGate(const json& summary,
                                             const std::vector<GateBound>& bounds) {
  std::vector<GateCase> cases;
  for (const GateBound& b : bounds) {
    for (const json& cell : summary["cells"]) {
      double measured = 0.0;
      if (!Lookup(cell, b.name, &measured)) {
        return Status::Error(b.origin + " " + b.name +
                             ": no such statistic in the summary (metric.stat with stat one of "
                             "min, median, mean, p95, max, rmse; or success_rate)");
      }
      // NaN (no trials) fails every bound.
      const bool passed = b.is_max ? measured <= b.value : measured >= b.value;
      cases.push_back({b, cell["label"].get<std::string>(), measured, passed});
    }
  }
  return cases;
}

std::string GateJunitXml(const std::vector<GateCase>& cases) {
  int failures = 0;
  for (const GateCase& c : cases) failures += !c.passed;
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += "<testsuites name=\"trisense gate\" tests=\"" + std::to_string(cases.size()) +
         "\" failures=\"" + std::to_string(failures) + "\">\n";
  xml += "  <testsuite name=\"gate\" tests=\"" + std::to_string(cases.size()) + "\" failures=\"" +
         std::to_string(failures) + "\" errors=\"0\">\n";
  for (const GateCase& c : cases) {
    xml += "    <testcase classname=\"gate." + XmlEscape(c.cell) + "\" name=\"" +
           XmlEscape(Condition(c.bound)) + "\">";
    if (!c.passed) {
      xml += "\n      <failure message=\"" +
             XmlEscape("measured " + Number(c.measured) + ", bound " + Condition(c.bound)) + "\">" +
             XmlEscape(c.bound.name + " = " + Number(c.measured) + " in cell " + c.cell + " (" +
                       c.bound.origin + ")") +
             "</failure>\n    ";
    }
    xml += "</testcase>\n";
  }
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

std::string GateMarkdown(const std::vector<GateCase>& cases) {
  int failures = 0;
  for (const GateCase& c : cases) failures += !c.passed;
  std::string md =
      failures ? "## Accuracy gate: FAILED (" + std::to_string(failures) + " of " +
                     std::to_string(cases.size()) + " bounds)\n\n"
               : "## Accuracy gate: passed (" + std::to_string(cases.size()) + " bounds)\n\n";
  md += "| bound | cell | measured | verdict |\n|---|---|---|---|\n";
  for (const GateCase& c : cases)
    md += "| `" + Condition(c.bound) + "` | " + c.cell + " | " + Number(c.measured) + " | " +
          (c.passed ? "pass" : "**FAIL**") + " |\n";
  return md;
}

}  // namespace trisense::eval
