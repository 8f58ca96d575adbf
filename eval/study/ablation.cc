#include "eval/study/ablation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/fusion/pipeline.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "eval/metrics/metrics.h"
#include "eval/stats/quantile.h"
#include "sim/dataset/simulate.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

const char* const kVariants[] = {"wheel only",          "global scale (first and last plate)",
                                 "local scale (eq. 2)", "+ optimisation (eq. 10)",
                                 "+ re-sync",           "+ plate size"};
constexpr int kVariantCount = 6;

double Number(const json& j) { return j.is_number() ? j.get<double>() : NAN; }

}  // namespace

core::Expected<std::string> RunAblation(const fs::path& out, const AblationOptions& o) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return core::Status::Error(out.string() + ": cannot create folder: " + ec.message());
  cv::setNumThreads(1);
  std::vector<std::vector<double>> values(kVariantCount);
  int ok = 0, better = 0, trials = 0;
  core::CsvWriter csv({"seed", "status", "e_wheel_pct", "e_tri_global_pct", "e_tri_local_pct",
                       "e_tri_optimized_pct", "e_tri_resynced_pct", "e_tri_plate_size_pct",
                       "encoder_scale_plate_size"});
  for (int i = 0; i < o.seeds; ++i) {
    const std::uint64_t seed = o.first_seed + static_cast<std::uint64_t>(i);
    std::vector<sim::Override> overrides = o.overrides;
    overrides.push_back({"seed", std::to_string(seed)});
    core::Expected<sim::Scenario> scenario = sim::LoadScenario(o.scenario, overrides);
    if (!scenario.ok()) return scenario.status();
    const fs::path run = out / ("seed_" + std::to_string(seed));
    if (o.log) o.log("seed " + std::to_string(seed) + ": simulate");
    sim::SimulateOptions so;
    so.threads = o.threads;
    core::Expected<sim::SimulateSummary> simulated = sim::Simulate(*scenario, run, so);
    if (!simulated.ok()) return simulated.status();
    double plate_kappa = NAN;
    json m, mp;
    for (bool plate_size : {false, true}) {
      if (o.log)
        o.log("seed " + std::to_string(seed) +
              (plate_size ? ": fuse with the plate size" : ": fuse"));
      core::FusionOptions fo;
      fo.use_plate_size = plate_size;
      const fs::path fused_root = plate_size ? run / "plate_size" : run;
      core::Expected<core::FusionSummary> fused = core::Fuse(run / "dataset", fused_root, fo);
      if (!fused.ok()) return fused.status();
      core::Expected<json> metrics = Evaluate(run / "truth", fused_root / "fused");
      if (!metrics.ok()) return metrics.status();
      TS_RETURN_IF_ERROR(core::WriteTextFile(fused_root / "metrics.json", metrics->dump(2) + "\n"));
      (plate_size ? mp : m) = *metrics;
      if (plate_size) plate_kappa = fused->encoder_scale;
    }
    if (!o.keep_images) fs::remove_all(run / "dataset" / "camera" / "images", ec);
    ++trials;
    const bool trial_ok = m["status"] == "ok";
    ok += trial_ok;
    const double wheel = Number(m["e_wheel_pct"]);
    const json& by = m["e_tri_pct_by_stage"];
    const double row[kVariantCount] = {wheel,
                                       trial_ok ? Number(by["global_scale"]) : NAN,
                                       trial_ok ? Number(by["scale"]) : NAN,
                                       trial_ok ? Number(by["optimized"]) : NAN,
                                       trial_ok ? Number(m["e_tri_pct"]) : NAN,
                                       mp["status"] == "ok" ? Number(mp["e_tri_pct"]) : NAN};
    for (int v = 0; v < kVariantCount; ++v) values[v].push_back(row[v]);
    better += trial_ok && row[4] < wheel;
    csv.Add(static_cast<long long>(seed)).Add(m["status"].get<std::string>());
    for (double x : row) csv.Add(x);
    csv.Add(plate_kappa);
    csv.EndRow();
    TS_RETURN_IF_ERROR(core::WriteTextFile(out / "ablation.csv", csv.text()));
  }
  std::string table = "| variant | median e_tri_pct | p95 e_tri_pct |\n|---|---|---|\n";
  char line[256];
  for (int v = 0; v < kVariantCount; ++v) {
    std::snprintf(line, sizeof(line), "| %s | %.3f | %.3f |\n", kVariants[v],
                  Quantile(values[v], 0.5), Quantile(values[v], 0.95));
    table += line;
  }
  std::snprintf(line, sizeof(line),
                "\n%d trials, %d with status ok; the fused result (+ re-sync) beats the wheel in "
                "%d (%.0f %%).\n",
                trials, ok, better, 100.0 * better / std::max(1, trials));
  table += line;
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "ablation.md", table));
  return table;
}

}  // namespace trisense::eval
