#include "eval/report/study_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>

#include "core/geometry/alignment.h"
#include "core/gpr/display_chain.h"
#include "core/gpr/radargram_image.h"
#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/tum.h"
#include "eval/metrics/metrics.h"
#include "eval/report/chart.h"
#include "eval/stats/quantile.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Metric(const TrialRecord& r, const char* name) {
  const auto it = r.metrics.find(name);
  return it != r.metrics.end() && it->is_number() ? it->get<double>() : kInf;
}

Expected<std::vector<Eigen::Vector3d>> ReadXyz(const fs::path& path) {
  Expected<core::CsvTable> t = core::CsvTable::Read(path, {"x_m", "y_m", "z_m"});
  if (!t.ok()) return t.status();
  std::vector<Eigen::Vector3d> out;
  for (size_t r = 0; r < t->rows(); ++r)
    out.push_back({*t->Double(r, "x_m"), *t->Double(r, "y_m"), *t->Double(r, "z_m")});
  return out;
}

bool ParseValue(const std::string& text, double* v) {
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

}  // namespace

Expected<core::ImageRgb8> TrajectoryFigure(const fs::path& run,
                                           std::vector<std::pair<double, double>>* scan_error) {
  Expected<std::vector<Eigen::Vector3d>> truth = ReadXyz(run / "truth" / "gpr_scans.csv");
  if (!truth.ok()) return truth.status();
  Chart chart("Top view (deck frame)", "x (m)", "y (m)");
  chart.SetEqualAspect();
  std::vector<double> tx, ty;
  for (const Eigen::Vector3d& p : *truth) tx.push_back(p.x()), ty.push_back(p.y());
  chart.AddLine("truth (GPR origin)", tx, ty, {60, 60, 60});
  // The VO camera, Sim(3)-aligned to the true camera by timestamp.
  const Expected<std::vector<core::StampedPose>> vo =
      core::ReadTum(run / "fused" / "vo_trajectory.tum");
  const Expected<std::vector<core::StampedPose>> cam =
      core::ReadTum(run / "truth" / "camera_poses.tum");
  if (vo.ok() && cam.ok()) {
    std::vector<Eigen::Vector3d> a, b;
    MatchCentres(*vo, *cam, &a, &b);
    if (a.size() >= 3) {
      const core::Sim3d to_deck = core::AlignUmeyama(a, b, true);
      std::vector<double> x, y;
      for (const Eigen::Vector3d& p : a) {
        const Eigen::Vector3d q = to_deck * p;
        x.push_back(q.x()), y.push_back(q.y());
      }
      chart.AddLine("VO camera (Sim(3) aligned)", x, y, PaletteColor(3));
    }
  }
  // The fused scans, SE(3)-aligned onto the true ones (as metrics.json's ATE).
  const Expected<std::vector<Eigen::Vector3d>> fused = ReadXyz(run / "fused" / "gpr_scans.csv");
  const Expected<core::CsvTable> truth_l =
      core::CsvTable::Read(run / "truth" / "gpr_scans.csv", {"l_m"});
  if (fused.ok() && fused->size() >= 3 && truth_l.ok()) {
    const size_t n = std::min(fused->size(), truth->size());
    const std::vector<Eigen::Vector3d> a(fused->begin(), fused->begin() + n);
    const std::vector<Eigen::Vector3d> b(truth->begin(), truth->begin() + n);
    const core::Sim3d to_deck = core::AlignUmeyama(a, b, false);
    std::vector<double> x, y;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d q = to_deck * a[i];
      x.push_back(q.x()), y.push_back(q.y());
      if (scan_error) scan_error->push_back({*truth_l->Double(i, "l_m"), (q - b[i]).norm()});
    }
    chart.AddLine("fused GPR (SE(3) aligned)", x, y, PaletteColor(0));
  } else {
    chart.SetNote("no fused scans (the fusion failed)");
  }
  return chart.Render(1000, 560);
}

Expected<core::ImageRgb8> RadargramFigure(const fs::path& run) {
  Expected<core::DztFile> dzt = core::ReadDzt(run / "dataset" / "gpr" / "line.dzt");
  if (!dzt.ok()) return dzt.status();
  Expected<core::Bscan> b = core::ProcessForDisplay(*dzt, 0, core::DisplayChain{});
  if (!b.ok()) return b.status();
  core::RadargramStyle style;
  style.scans_per_m = dzt->headers[0].rhf_spm;
  style.eps_r = dzt->headers[0].rhf_epsr;
  style.height_px = 400;
  style.max_width_px = 1400;
  const Expected<core::CsvTable> tssm = core::CsvTable::Read(run / "fused" / "tssm.csv", {"scan"});
  if (tssm.ok()) {
    for (size_t r = 0; r < tssm->rows(); ++r)
      style.marker_scans.push_back(*tssm->Double(r, "scan"));
  }
  style.title =
      "radargram, " + std::to_string(style.marker_scans.size()) + " fused TSSMs marked in red";
  return core::RenderRadargram(*b, style);
}

core::ImageRgb8 ErrorDistributionFigure(const std::vector<TrialRecord>& records) {
  std::vector<double> tri, wheel;
  int failed = 0;
  for (const TrialRecord& r : records) {
    const double t = Metric(r, "e_tri_pct"), w = Metric(r, "e_wheel_pct");
    if (std::isfinite(t)) tri.push_back(t);
    if (std::isfinite(w)) wheel.push_back(w);
    failed += r.status != "ok";
  }
  double hi = 0.0;
  for (double v : tri) hi = std::max(hi, v);
  for (double v : wheel) hi = std::max(hi, v);
  hi = hi > 0 ? hi * 1.05 : 1.0;
  constexpr int kBins = 24;
  const auto histogram = [&](const std::vector<double>& v) {
    std::vector<double> x, y;
    std::vector<double> counts(kBins, 0.0);
    for (double e : v) counts[std::min(kBins - 1, static_cast<int>(e / hi * kBins))] += 1;
    for (int i = 0; i < kBins; ++i) {
      // Steps: both edges of each bin at its count.
      x.push_back(hi * i / kBins), y.push_back(counts[i]);
      x.push_back(hi * (i + 1) / kBins), y.push_back(counts[i]);
    }
    return std::make_pair(x, y);
  };
  Chart chart("End-to-end distance error over the trials", "error (% of d_gt)", "trials");
  const auto [tx, ty] = histogram(tri);
  const auto [wx, wy] = histogram(wheel);
  char note[160];
  std::snprintf(
      note, sizeof(note),
      "%zu trials; median e_tri %.3f %%, e_wheel %.3f %%; %d failed (e_tri +inf, not drawn)",
      records.size(), Quantile(tri, 0.5), Quantile(wheel, 0.5), failed);
  chart.SetNote(note);
  chart.AddLine("e_wheel_pct (wheel alone, eq. 12)", wx, wy, PaletteColor(1));
  chart.AddLine("e_tri_pct (fused, eq. 11)", tx, ty, PaletteColor(0));
  return chart.Render();
}

namespace {

using ByValue = std::vector<std::pair<double, const TrialRecord*>>;

// The trials by the key's value, ascending; non-numeric values (choice of
// words) by their rank in `words`, which lists them.
ByValue TrialsByValue(const std::vector<TrialRecord>& records, const std::string& key,
                      std::map<std::string, int>* words) {
  for (const TrialRecord& r : records) {
    const std::string v = r.overrides.value(key, std::string());
    double d = 0;
    if (!ParseValue(v, &d)) words->emplace(v, 0);
  }
  int rank = 0;
  for (auto& [w, i] : *words) i = rank++;
  ByValue by_value;
  for (const TrialRecord& r : records) {
    const std::string v = r.overrides.value(key, std::string());
    double d = 0;
    if (!ParseValue(v, &d)) d = (*words)[v];
    by_value.push_back({d, &r});
  }
  std::sort(by_value.begin(), by_value.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return by_value;
}

// Groups: one per distinct value (a sweep of at most 12), or about eight
// equal-count bins (a draw).
std::vector<ByValue> Groups(const ByValue& by_value, bool* per_value) {
  std::vector<ByValue> groups;
  std::map<double, int> distinct;
  for (const auto& e : by_value) distinct[e.first]++;
  *per_value = distinct.size() <= 12;
  if (*per_value) {
    for (const auto& [value, count] : distinct) {
      groups.emplace_back();
      for (const auto& e : by_value) {
        if (e.first == value) groups.back().push_back(e);
      }
    }
    return groups;
  }
  const size_t n_groups = std::min<size_t>(8, by_value.size());
  for (size_t g = 0; g < n_groups; ++g) {
    const size_t lo = g * by_value.size() / n_groups, hi = (g + 1) * by_value.size() / n_groups;
    groups.emplace_back(by_value.begin() + lo, by_value.begin() + hi);
  }
  return groups;
}

// Per group: the key's median value, e_tri's median, p5 and p95, e_wheel's
// median, and the share of trials that succeeded (%).
struct GroupFigures {
  std::vector<double> x, median, p5, p95, wheel, rate;
};

GroupFigures FiguresOf(const std::vector<ByValue>& groups) {
  GroupFigures f;
  for (const auto& g : groups) {
    if (g.empty()) continue;
    std::vector<double> values, tri, wh;
    int ok = 0;
    for (const auto& [v, r] : g) {
      values.push_back(v);
      tri.push_back(Metric(*r, "e_tri_pct"));
      wh.push_back(Metric(*r, "e_wheel_pct"));
      ok += r->status == "ok";
    }
    f.x.push_back(Quantile(values, 0.5));
    f.median.push_back(Quantile(tri, 0.5));
    f.p5.push_back(Quantile(tri, 0.05));
    f.p95.push_back(Quantile(tri, 0.95));
    f.wheel.push_back(Quantile(wh, 0.5));
    f.rate.push_back(100.0 * ok / g.size());
  }
  return f;
}

}  // namespace

core::ImageRgb8 KeyFigure(const std::vector<TrialRecord>& records, const std::string& key,
                          bool success) {
  std::map<std::string, int> words;
  const ByValue by_value = TrialsByValue(records, key, &words);
  bool per_value = true;
  GroupFigures f = FiguresOf(Groups(by_value, &per_value));
  std::string x_label = key;
  if (!words.empty()) {
    x_label += " (";
    for (const auto& [w, i] : words) x_label += (i ? ", " : "") + std::to_string(i) + "=" + w;
    x_label += ")";
  }
  if (success) {
    Chart chart("Success rate against " + key, x_label, "success (%)");
    chart.AddLine("success rate", f.x, f.rate, PaletteColor(2));
    chart.AddPoints("", f.x, f.rate, PaletteColor(2));
    return chart.Render();
  }
  Chart chart("End-to-end error against " + key, x_label, "error (% of d_gt)");
  chart.SetNote("median and p5-p95 of e_tri_pct per " +
                std::string(per_value ? "value" : "bin of equal trial count") +
                "; a failed trial counts as +inf (clipped)");
  // Clip +inf for drawing at the top of what is finite.
  double top = 0.0;
  for (const auto* v : {&f.median, &f.p95, &f.wheel})
    for (double e : *v) top = std::isfinite(e) ? std::max(top, e) : top;
  for (auto* v : {&f.median, &f.p5, &f.p95, &f.wheel})
    for (double& e : *v) e = std::isfinite(e) ? e : top * 1.1;
  chart.AddBand("e_tri_pct p5-p95", f.x, f.p5, f.p95, PaletteColor(0));
  chart.AddLine("e_tri_pct median", f.x, f.median, PaletteColor(0));
  chart.AddLine("e_wheel_pct median", f.x, f.wheel, PaletteColor(1));
  return chart.Render();
}

core::ImageRgb8 OutcomeFigure(const std::vector<TrialRecord>& records) {
  std::map<std::string, int> counts;
  int ok = 0;
  for (const TrialRecord& r : records) {
    if (r.status == "ok") {
      ++ok;
    } else {
      std::string reason = r.reason.substr(0, 70);
      if (r.reason.size() > 70) reason += "...";
      ++counts[reason];
    }
  }
  std::vector<std::string> labels = {"ok"};
  std::vector<double> values = {static_cast<double>(ok)};
  for (const auto& [reason, count] : counts) labels.push_back(reason), values.push_back(count);
  Chart chart("Trial outcomes", "trials", "");
  chart.SetNote(counts.empty() ? "no trial failed"
                               : std::to_string(records.size() - ok) + " failed trials by reason");
  chart.SetBars(labels, values, PaletteColor(counts.empty() ? 2 : 1));
  return chart.Render(1000, 120 + 40 * static_cast<int>(labels.size()));
}

}  // namespace trisense::eval
