#include "eval/study/ablation.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/fusion/fusion_run.h"
#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "eval/stats/quantile.h"
#include "eval/study/trial_log.h"

namespace trisense::eval {

using json = nlohmann::ordered_json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const char* const kVariants[] = {"wheel only",          "global scale (first and last plate)",
                                 "local scale (eq. 2)", "+ optimisation (eq. 10)",
                                 "+ re-sync",           "+ plate size"};
constexpr int kVariantCount = 6;

// A trial's figure; +inf where it has none (a failed trial), as in every summary.
double Number(const json& j) { return j.is_number() ? j.get<double>() : kInf; }

}  // namespace

bool RecordGlobalScaleVariant(const char* stage, core::FusionRun& r) {
  if (std::string_view(stage) != "correspondence") return true;
  r.stages["global_scale"] = {{"tssms", core::TssmJson(core::GlobalScaleTssms(r))}};
  return true;
}

core::Expected<AblationOutcome> RunAblation(MonteCarloOptions o) {
  o.spec.consecutive_seeds = true;
  o.trial_args = {"--global-scale-variant"};
  o.spec.sweeps = {Sweep{"fusion.use_plate_size", {"false", "true"}}};
  core::Expected<StudyOutcome> study = RunMonteCarlo(o);
  if (!study.ok()) return study.status();
  const core::Expected<TrialLog> log = ReadTrialLog(o.out / "trials.jsonl");
  if (!log.ok()) return log.status();
  // Per seed: the stages from the trial without the plate size, the last
  // variant from the one with it.
  const int seeds = o.spec.trials;
  std::vector<const TrialRecord*> plain(seeds, nullptr), plate(seeds, nullptr);
  for (const TrialRecord& r : log->records) {
    const int replicate = r.trial % seeds;
    (r.cell == 0 ? plain : plate)[replicate] = &r;
  }
  std::vector<std::vector<double>> values(kVariantCount);
  core::CsvWriter csv({"seed", "status", "status_plate_size", "e_wheel_pct", "e_tri_global_pct",
                       "e_tri_local_pct", "e_tri_optimized_pct", "e_tri_resynced_pct",
                       "e_tri_plate_size_pct", "encoder_scale_plate_size"});
  int ok = 0, better = 0, done = 0;
  for (int s = 0; s < seeds; ++s) {
    if (!plain[s] || !plate[s]) continue;  // not in this shard
    ++done;
    const json& m = plain[s]->metrics;
    const json by = m.value("e_tri_pct_by_stage", json::object());
    const double row[kVariantCount] = {Number(m.value("e_wheel_pct", json())),
                                       Number(by.value("global_scale", json())),
                                       Number(by.value("scale", json())),
                                       Number(by.value("optimized", json())),
                                       Number(m.value("e_tri_pct", json())),
                                       Number(plate[s]->metrics.value("e_tri_pct", json()))};
    for (int v = 0; v < kVariantCount; ++v) values[v].push_back(row[v]);
    ok += plain[s]->status == "ok" && plate[s]->status == "ok";
    better += row[4] < row[0];
    csv.Add(static_cast<long long>(plain[s]->seed)).Add(plain[s]->status).Add(plate[s]->status);
    for (double x : row) csv.Add(x);
    csv.Add(Number(plate[s]->metrics.value("encoder_scale", json())));
    csv.EndRow();
  }
  TS_RETURN_IF_ERROR(core::WriteTextFile(o.out / "ablation.csv", csv.text()));
  std::string table = "| variant | median e_tri_pct | p95 e_tri_pct |\n|---|---|---|\n";
  char line[256];
  for (int v = 0; v < kVariantCount; ++v) {
    std::snprintf(line, sizeof(line), "| %s | %.3f | %.3f |\n", kVariants[v],
                  Quantile(values[v], 0.5), Quantile(values[v], 0.95));
    table += line;
  }
  std::snprintf(line, sizeof(line),
                "\n%d seeds, %d with both fusions ok (a failed one counts as +inf above); the "
                "fused result (+ re-sync) beats the wheel in %d (%.0f %%).\n",
                done, ok, better, 100.0 * better / std::max(1, done));
  table += line;
  TS_RETURN_IF_ERROR(core::WriteTextFile(o.out / "ablation.md", table));
  return AblationOutcome{*study, table};
}

}  // namespace trisense::eval
