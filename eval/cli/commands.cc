#include "eval/cli/commands.h"
#include "eval/json_file/json_file.h"

#include <opencv2/core.hpp>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/fusion/pipeline.h"
#include "core/gpr/display_chain.h"
#include "core/gpr/radargram_image.h"
#include "core/io/csv.h"
#include "core/io/dzt.h"
#include "core/io/file_util.h"
#include "core/io/image.h"
#include "core/plans/plans.h"
#include "eval/cli/exit_codes.h"
#include "eval/cli/progress.h"
#include "eval/fusion_keys/fusion_keys.h"
#include "eval/metrics/metrics.h"
#include "eval/plan_scores/plan_scores.h"
#include "eval/study/ablation.h"
#include "eval/texture_stats/texture_stats.h"
#include "eval/viewer/viewer.h"
#include "sim/dataset/simulate.h"
#include "sim/scenario/scenario.h"

namespace trisense::eval {

namespace fs = std::filesystem;

namespace {

// The scenario with --set and --seed applied; nullopt after printing the error.
std::optional<sim::Scenario> ResolveScenario(const SimulateArgs& args) {
  std::vector<sim::Override> overrides;
  for (const std::string& s : args.sets) {
    core::Expected<sim::Override> o = sim::ParseOverride(s);
    if (!o.ok()) {
      Fail(o.status().message(), kExitBadInput);
      return std::nullopt;
    }
    overrides.push_back(*o);
  }
  if (args.seed) {
    const core::Expected<std::uint64_t> seed = sim::ParseSeed(*args.seed, "--seed");
    if (!seed.ok()) {
      Fail(seed.status().message(), kExitBadInput);
      return std::nullopt;
    }
    overrides.push_back({"seed", std::to_string(*seed)});
  }
  core::Expected<sim::Scenario> scenario = LoadFusionScenario(args.scenario, overrides);
  if (!scenario.ok()) {
    Fail(scenario.status().message(), kExitBadInput);
    return std::nullopt;
  }
  return *scenario;
}

// The resolved scenario, seed and version beside a run's results.
core::Status WriteRunInfo(const fs::path& out, const sim::Scenario& scenario,
                          const std::string& command) {
  TS_RETURN_IF_ERROR(
      core::WriteTextFile(out / "scenario.resolved.yaml", sim::FormatScenario(scenario)));
  const nlohmann::ordered_json info = {{"command", command},
                                       {"scenario", scenario.name},
                                       {"seed", scenario.seed},
                                       {"version", TRISENSE_VERSION}};
  return core::WriteTextFile(out / "run.json", info.dump(2) + "\n");
}

// What a run folder holds; `simulate` and `run` replace it only when forced,
// so old results are never left beside a new survey.
const char* const kRunOutputs[] = {"dataset",      "truth",    "fused",
                                   "metrics.json", "run.json", "scenario.resolved.yaml",
                                   "report",       "viewer",   "map"};

// Empties `out` of an old run's outputs (only when forced) and creates it.
int PrepareRunFolder(const fs::path& out, bool force) {
  std::error_code ec;
  std::string held;
  for (const char* name : kRunOutputs) {
    if (fs::exists(fs::symlink_status(out / name)))
      held += (held.empty() ? "" : ", ") + std::string(name);
  }
  if (!held.empty() && !force)
    return Fail(out.string() + " already holds a run (" + held +
                    "); --force replaces it, or choose another --out",
                kExitBadInput);
  for (const char* name : kRunOutputs) fs::remove_all(out / name, ec);
  fs::create_directories(out, ec);
  if (ec) return Fail(out.string() + ": cannot create folder: " + ec.message(), kExitBadInput);
  return 0;
}

// `run --simulated DIR`: DIR's dataset/ and truth/ linked into `out`, after
// checking that DIR simulated this very scenario (its fusion keys aside,
// which the simulation never reads).
int LinkSimulated(const sim::Scenario& scenario, const fs::path& simulated, const fs::path& out,
                  bool force) {
  for (const char* name : {"dataset", "truth", "scenario.resolved.yaml"}) {
    if (!fs::exists(simulated / name))
      return Fail("--simulated " + simulated.string() + ": not a simulated run (no " + name + ")",
                  kExitBadInput);
  }
  core::Expected<sim::Scenario> there =
      sim::LoadScenario((simulated / "scenario.resolved.yaml").string(), {});
  if (!there.ok()) return Fail(there.status().message(), kExitBadInput);
  const auto survey = [](sim::Scenario s) {
    s.name.clear();
    s.fusion.settings.clear();
    return sim::FormatScenario(s);
  };
  if (survey(*there) != survey(scenario))
    return Fail("--simulated " + simulated.string() +
                    ": simulated another survey (its scenario differs in more than fusion keys)",
                kExitBadInput);
  if (const int code = PrepareRunFolder(out, force); code != 0) return code;
  const core::Status info = WriteRunInfo(out, scenario, "run");
  if (!info.ok()) return Fail(info.message(), kExitBadInput);
  std::error_code ec;
  for (const char* name : {"dataset", "truth"}) {
    // Relative, so that the two folders can move together (a study folder).
    const fs::path target = fs::relative(fs::absolute(simulated / name), fs::absolute(out), ec);
    if (!ec) fs::create_directory_symlink(target, out / name, ec);
    if (ec)
      return Fail((out / name).string() + ": cannot link to the simulated survey: " + ec.message(),
                  kExitBadInput);
  }
  return 0;
}

int SimulateInto(const sim::Scenario& scenario, const fs::path& out, int threads, bool force,
                 const std::string& command, core::HeldImages* hold_images = nullptr) {
  if (const int code = PrepareRunFolder(out, force); code != 0) return code;
  const core::Status info = WriteRunInfo(out, scenario, command);
  if (!info.ok()) return Fail(info.message(), kExitBadInput);
  Progress progress;
  sim::SimulateOptions options;
  options.threads = threads;
  options.hold_images = hold_images;
  options.progress = [&](const std::string& stage, size_t done, size_t total) {
    progress.Update(stage, done, total);
  };
  core::Expected<sim::SimulateSummary> summary = sim::Simulate(scenario, out, options);
  progress.Finish();
  if (!summary.ok()) return Fail(summary.status().message(), kExitFailed);
  std::fprintf(
      stderr,
      "simulated %s (seed %llu): %zu frames, %zu GPR scans, %.1f s, %.2f m of track -> %s\n",
      scenario.name.c_str(), static_cast<unsigned long long>(scenario.seed), summary->frames,
      summary->scans, summary->duration_s, summary->path_length_m, out.string().c_str());
  return 0;
}

}  // namespace

int RunSimulate(const SimulateArgs& args) {
  const std::optional<sim::Scenario> scenario = ResolveScenario(args);
  if (!scenario) return kExitBadInput;
  return SimulateInto(*scenario, args.out, args.threads, args.force, "simulate");
}

int RunTexture(const SimulateArgs& args, int frames) {
  const std::optional<sim::Scenario> scenario = ResolveScenario(args);
  if (!scenario) return kExitBadInput;
  int measured = 0;
  const core::Expected<TextureStats> stats =
      SurveyTexture(*scenario, frames, args.threads, &measured);
  if (!stats.ok()) return Fail(stats.status().message(), kExitBadInput);
  std::printf(
      "| frames | RMS | DoG 1-2 | DoG 2-4 | DoG 4-8 | FAST /10^4 px | excess kurtosis |\n"
      "|---|---|---|---|---|---|---|\n%s\n",
      TextureRow(scenario->name + " (" + std::to_string(measured) + " plate-free frames)", *stats)
          .c_str());
  return 0;
}

int RunKeys() {
  std::printf("| key | type | default | unit | meaning |\n|---|---|---|---|---|\n");
  for (const sim::KeyDoc& k : sim::ScenarioKeyDocs()) {
    std::printf("| `%s` | %s | %s | %s | %s |\n", k.key.c_str(), k.type.c_str(),
                k.default_value.c_str(), k.unit.c_str(), k.description.c_str());
  }
  // The fusion's keys, as a scenario's fusion: block (and `fuse --config`) sets them.
  for (const core::FusionKeyDoc& k : core::FusionKeyDocs()) {
    std::printf("| `fusion.%s` | %s | %s | %s | %s |\n", k.key.c_str(), k.type.c_str(),
                k.default_value.c_str(), k.unit.c_str(), k.description.c_str());
  }
  return 0;
}

namespace {

// The fusion with a progress line, single-threaded OpenCV (a study runs many
// at once), and its warnings printed.
core::Expected<core::FusionSummary> FuseWithProgress(const fs::path& dataset, const fs::path& out,
                                                     const core::FusionOptions& options,
                                                     const core::AfterStageFn& after_stage = {},
                                                     const core::HeldImages* held = nullptr) {
  Progress progress;
  cv::setNumThreads(1);
  core::Expected<core::FusionSummary> summary = core::Fuse(
      dataset, out, options,
      [&](const std::string& stage, size_t done, size_t total) {
        progress.Update(stage, done, total);
      },
      after_stage, held);
  progress.Finish();
  if (summary.ok()) {
    for (const std::string& w : summary->warnings)
      std::fprintf(stderr, "trisense: warning: %s\n", w.c_str());
  }
  return summary;
}

}  // namespace

int RunFuse(const FuseArgs& args) {
  core::FusionOptions options;
  if (!args.config.empty()) {
    core::Expected<core::FusionOptions> read = core::ReadFusionOptions(args.config);
    if (!read.ok()) return Fail(read.status().message(), kExitBadInput);
    options = *read;
  }
  if (!args.vo_import.empty()) options.vo_import = args.vo_import;
  if (!fs::exists(fs::path(args.dataset) / "camera" / "frames.csv")) {
    return Fail(args.dataset + ": not a dataset folder (no camera/frames.csv)", kExitBadInput);
  }
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) return Fail(args.out + ": cannot create folder: " + ec.message(), kExitBadInput);
  const core::Expected<core::FusionSummary> summary =
      FuseWithProgress(args.dataset, args.out, options);
  if (!summary.ok()) return Fail(summary.status().message(), kExitBadInput);
  std::fprintf(stderr, "fused %s: %d of %d frames tracked, %d keyframes, %d points -> %s/fused\n",
               args.dataset.c_str(), summary->vo.tracked, summary->vo.frames, summary->vo.keyframes,
               summary->vo.points, args.out.c_str());
  if (!summary->ok) return Fail("fusion failed: " + summary->reason, kExitFailed);
  return 0;
}

int RunEvaluate(const std::string& run_dir) {
  core::Expected<nlohmann::ordered_json> metrics = EvaluateRun(run_dir);
  if (!metrics.ok()) return Fail(metrics.status().message(), kExitBadInput);
  // The plans that `map` made are scored again with the rest.
  if (fs::exists(fs::path(run_dir) / "map" / "map.json")) {
    const core::Expected<nlohmann::ordered_json> scores = ScorePlans(run_dir);
    if (!scores.ok()) return Fail(scores.status().message(), kExitBadInput);
    metrics->update(*scores);
  }
  const core::Status written =
      core::WriteTextFile(fs::path(run_dir) / "metrics.json", metrics->dump(2) + "\n");
  if (!written.ok()) return Fail(written.message(), kExitFailed);
  const nlohmann::ordered_json& m = *metrics;
  if (m["status"] == "ok")
    std::fprintf(stderr, "%s: status ok, e_tri %.4f m (%.2f %%), e_wheel %.4f m (%.2f %%)\n",
                 run_dir.c_str(), m["e_tri_m"].get<double>(), m["e_tri_pct"].get<double>(),
                 m["e_wheel_m"].get<double>(), m["e_wheel_pct"].get<double>());
  else
    std::fprintf(stderr, "%s: status %s: %s\n", run_dir.c_str(),
                 m["status"].get<std::string>().c_str(), m["reason"].get<std::string>().c_str());
  return (*metrics)["status"] == "ok" ? 0 : kExitFailed;
}

namespace {

// One line of the plans' scores; a plan that was not made is said so.
void PrintPlanScores(const nlohmann::ordered_json& scores) {
  const auto stat = [&](const char* key, const char* s) { return PlanScore(scores, key, s); };
  const auto share = [&](const char* key) { return PlanScore(scores, key); };
  char surface[160] = "no surface plan";
  if (std::isfinite(share("map_mosaic_tiles_matched")))
    std::snprintf(surface, sizeof surface,
                  "mosaic shift p95 %.1f mm (%.0f %% of tiles matched, %.0f %% of the deck)",
                  1000.0 * stat("map_mosaic_shift_m", "p95"),
                  100.0 * share("map_mosaic_tiles_matched"), 100.0 * share("map_surface_coverage"));
  std::fprintf(stderr,
               "plans scored: %s; picks along %.1f mm / depth %.1f mm (median), %.0f %% of bars "
               "found, %.0f %% spurious; GPR plan %.0f %% of the deck\n",
               surface, 1000.0 * stat("map_pick_along_error_m", "median"),
               1000.0 * stat("map_pick_depth_error_m", "median"), 100.0 * share("map_bars_found"),
               100.0 * share("map_spurious_picks"), 100.0 * share("map_gpr_coverage"));
}

// RUN_DIR/map/ from dataset/ and fused/; with the truth, its scores go into
// map.json ("scores") and metrics.json (map_*). Prints what it made.
core::Status MakeAndScorePlans(const fs::path& run_dir, double px_m,
                               const core::HeldImages* held = nullptr) {
  core::PlanOptions options;
  options.px_m = px_m;
  const fs::path map_dir = run_dir / "map";
  const core::Expected<core::PlansSummary> plans =
      core::MakePlans(run_dir / "dataset", run_dir / "fused", map_dir, options, held);
  if (!plans.ok()) return plans.status();
  for (const std::string& w : plans->warnings)
    std::fprintf(stderr, "trisense: warning: %s\n", w.c_str());
  std::fprintf(stderr,
               "plans of %s: surface %d x %d px at %.1f mm from %d frames, %d lanes, %d rebar "
               "picks, top mat at %.1f cm -> %s\n",
               run_dir.c_str(), plans->width, plans->height, 1000.0 * plans->px_m, plans->frames,
               plans->lanes, plans->picks, 100.0 * plans->top_mat_depth_m, map_dir.c_str());
  if (!fs::exists(run_dir / "truth")) {
    std::fprintf(stderr, "%s: no truth/: the plans are not scored\n", run_dir.c_str());
    return core::Status::Ok();
  }
  const core::Expected<nlohmann::ordered_json> scores = ScorePlans(run_dir);
  if (!scores.ok()) return scores.status();
  for (const fs::path& path : {map_dir / "map.json", run_dir / "metrics.json"}) {
    if (!fs::exists(path)) continue;
    core::Expected<nlohmann::ordered_json> read = ReadJsonFile(path);
    if (!read.ok()) return read.status();
    nlohmann::ordered_json& j = *read;
    if (path.filename() == "map.json") {
      j["scores"] = *scores;
    } else {
      j.update(*scores);
    }
    TS_RETURN_IF_ERROR(
        core::WriteTextFile(path, j.dump(path.filename() == "map.json" ? 1 : 2) + "\n"));
  }
  PrintPlanScores(*scores);
  return core::Status::Ok();
}

}  // namespace

int RunMap(const MapArgs& args) {
  if (!std::isfinite(args.mm_per_px) || args.mm_per_px < 0.0)
    return Fail("--mm-per-px " + core::FormatDouble(args.mm_per_px) + ": a spacing in mm (> 0)",
                kExitBadInput);
  const fs::path run_dir(args.run_dir);
  for (const char* need : {"dataset", "fused"}) {
    if (!fs::is_directory(run_dir / need))
      return Fail(args.run_dir + ": not a run folder (no " + need + "/)", kExitBadInput);
  }
  const core::Status made = MakeAndScorePlans(run_dir, args.mm_per_px / 1000.0);
  if (!made.ok()) return Fail(made.message(), kExitBadInput);
  return 0;
}

int RunView(const std::string& run_dir) {
  core::Expected<ViewerSummary> viewer = WriteViewer(run_dir);
  if (!viewer.ok()) return Fail(viewer.status().message(), kExitBadInput);
  std::fprintf(stderr, "viewer of %s: %d frames%s, %d scans%s%s -> %s\n", run_dir.c_str(),
               viewer->frames, viewer->images ? "" : " (images not kept)", viewer->scans,
               viewer->truth ? ", with the truth" : "", viewer->plans ? ", the deck plans" : "",
               (fs::path(run_dir) / "viewer" / "index.html").c_str());
  return 0;
}

int RunRadargram(const RadargramArgs& args) {
  const std::string ext = fs::path(args.out).extension().string();
  if (ext != ".png" && ext != ".PNG")
    return Fail("--out " + args.out + ": radargrams are written as PNG (name it .png)",
                kExitBadInput);
  if (!std::isfinite(args.clip_percentile) || args.clip_percentile <= 50.0 ||
      args.clip_percentile > 100.0)
    return Fail(
        "--clip " + core::FormatDouble(args.clip_percentile) + ": a percentile in (50, 100]",
        kExitBadInput);
  core::DisplayChain chain;
  chain.time_zero = args.time_zero;
  chain.dewow_ns = args.dewow_ns;
  chain.background = args.background;
  chain.tpow = args.tpow;
  chain.agc_ns = args.agc_ns;
  const core::Status checked = chain.Check();
  if (!checked.ok()) return Fail(checked.message(), kExitBadInput);
  core::Expected<core::DztFile> file = core::ReadDzt(args.dzt);
  if (!file.ok()) return Fail(file.status().message(), kExitBadInput);
  if (file->partial_scan_bytes > 0)
    std::fprintf(stderr,
                 "trisense: warning: %s: the last scan is cut short (%zu bytes); showing the %d "
                 "whole scans\n",
                 args.dzt.c_str(), file->partial_scan_bytes, file->scans());
  const core::Expected<core::Bscan> b = core::ProcessForDisplay(*file, args.channel, chain);
  if (!b.ok()) return Fail(args.dzt + ": " + b.status().message(), kExitBadInput);
  const core::DztHeader& h = file->headers[args.channel];
  core::RadargramStyle style;
  style.scans_per_m = h.rhf_spm;
  style.eps_r = h.rhf_epsr;
  style.clip_percentile = args.clip_percentile;
  style.title = fs::path(args.dzt).filename().string() + "  " + h.rh_antname + "  " +
                std::to_string(b->scans) + " scans";
  const core::Status written = core::WritePng(args.out, core::RenderRadargram(*b, style));
  if (!written.ok()) return Fail(written.message(), kExitFailed);
  std::fprintf(stderr, "radargram of %s: %d scans x %d samples -> %s\n", args.dzt.c_str(), b->scans,
               b->samples, args.out.c_str());
  return 0;
}

namespace {

// The paper's Table I with this run's figures beside it; a figure the run
// has not (a failed trial's e_tri) is a dash, and the reason follows.
void PrintTableI(const nlohmann::ordered_json& m) {
  const auto cell = [&](const char* key, int decimals) {
    char text[32] = "-";
    if (m.contains(key) && m[key].is_number())
      std::snprintf(text, sizeof text, "%.*f", decimals, m[key].get<double>());
    return std::string(text);
  };
  std::printf("\nTABLE I  ACCURACY TEST (first pass, d_gt = %s m)\n", cell("d_gt_m", 4).c_str());
  std::printf("                 e_tri      e_wheel    e_max\n");
  std::printf("paper  Error(m)  0.0310     0.0745     0.0816\n");
  std::printf("paper  Acc.(%%)   0.76       1.83       2.00\n");
  std::printf("ours   Error(m)  %-10s %-10s %-10s\n", cell("e_tri_m", 4).c_str(),
              cell("e_wheel_m", 4).c_str(), cell("e_max_m", 4).c_str());
  std::printf("ours   Acc.(%%)   %-10s %-10s %-10s\n", cell("e_tri_pct", 2).c_str(),
              cell("e_wheel_pct", 2).c_str(), cell("e_max_pct", 2).c_str());
  if (m["status"] != "ok")
    std::printf("status: %s (%s)\n", m["status"].get<std::string>().c_str(),
                m["reason"].get<std::string>().c_str());
}

}  // namespace

int RunRun(const SimulateArgs& args) {
  const std::optional<sim::Scenario> scenario = ResolveScenario(args);
  if (!scenario) return kExitBadInput;
  if (args.discard_images && !args.simulated.empty())
    return Fail("--discard-images: the survey of --simulated is on disk already", kExitBadInput);
  // Discarded, the images go from the simulator to the fusion in memory.
  core::HeldImages held;
  core::HeldImages* hold = args.discard_images ? &held : nullptr;
  const int code = args.simulated.empty()
                       ? SimulateInto(*scenario, args.out, args.threads, args.force, "run", hold)
                       : LinkSimulated(*scenario, args.simulated, args.out, args.force);
  if (code != 0) return code;
  const core::Expected<core::FusionOptions> options = FusionOptionsOf(*scenario);
  if (!options.ok()) return Fail(options.status().message(), kExitBadInput);
  const core::Expected<core::FusionSummary> fused = FuseWithProgress(
      fs::path(args.out) / "dataset", args.out, *options,
      args.global_scale_variant ? RecordGlobalScaleVariant : core::AfterStageFn(), hold);
  if (!fused.ok()) return Fail(fused.status().message(), kExitFailed);
  core::Expected<nlohmann::ordered_json> metrics = EvaluateRun(args.out);
  if (!metrics.ok()) return Fail(metrics.status().message(), kExitFailed);
  const core::Status written =
      core::WriteTextFile(fs::path(args.out) / "metrics.json", metrics->dump(2) + "\n");
  if (!written.ok()) return Fail(written.message(), kExitFailed);
  // The plans of a fused survey; a survey they cannot be made of is still a trial.
  if (args.map && fused->ok) {
    const core::Status plans = MakeAndScorePlans(args.out, 0.0, hold);
    if (!plans.ok())
      std::fprintf(stderr, "trisense: warning: no deck plans: %s\n", plans.message().c_str());
  }
  PrintTableI(*metrics);
  std::fprintf(stderr, "results in %s (metrics.json, fused/, dataset/, truth/%s)\n",
               args.out.c_str(), args.map && fused->ok ? ", map/" : "");
  return (*metrics)["status"] == "ok" ? 0 : kExitFailed;
}

}  // namespace trisense::eval
