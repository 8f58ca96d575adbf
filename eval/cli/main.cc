// trisense: simulate, fuse and evaluate encoder-camera-GPR surveys.
// The command line of DESIGN.md section 6. Exit codes: 0 done, 1 a trial or
// check failed (the result is written), 2 bad input or configuration.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "eval/cli/commands.h"
#include "eval/cli/study_commands.h"

namespace {

// The whole command line, for study.json.
std::string CommandLine(int argc, char** argv) {
  std::string line = "trisense";
  for (int i = 1; i < argc; ++i) line += std::string(" ") + argv[i];
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace trisense::eval;
  CLI::App app{"trisense: encoder-camera-GPR tri-sensor mapping bench"};
  app.require_subcommand(1);
  app.set_version_flag("--version", TRISENSE_VERSION_STRING);

  SimulateArgs sim_args;
  CLI::App* simulate =
      app.add_subcommand("simulate", "simulate a survey: DIR/dataset and DIR/truth");
  simulate->add_option("scenario", sim_args.scenario, "scenario YAML file")->required();
  simulate->add_option("--out", sim_args.out, "output folder")->required();
  simulate->add_option("--seed", sim_args.seed, "seed (overrides the scenario's)");
  simulate->add_option("--set", sim_args.sets, "override a scenario key: --set camera.fps=10");
  simulate->add_option("--threads", sim_args.threads, "worker threads (0: all cores)");
  simulate->add_flag("--force", sim_args.force, "replace a run already in the folder");

  SimulateArgs run_args;
  CLI::App* run =
      app.add_subcommand("run", "simulate + fuse + evaluate (default scenario: paper_bridge)");
  run->add_option("scenario", run_args.scenario,
                  "scenario YAML file (default: built-in paper_bridge)");
  run->add_option("--out", run_args.out, "output folder")->required();
  run->add_option("--seed", run_args.seed, "seed (overrides the scenario's)");
  run->add_option("--set", run_args.sets,
                  "override a scenario key: --set encoder.scale_error=0.015");
  run->add_option("--threads", run_args.threads, "worker threads (0: all cores)");
  run->add_flag("--force", run_args.force, "replace a run already in the folder");
  run->add_option("--simulated", run_args.simulated,
                  "fuse and score the survey simulated in this folder (same scenario up to its "
                  "fusion keys) instead of simulating it again");
  run->add_flag("--global-scale-variant", run_args.global_scale_variant,
                "also record the ablation's global-scale variant (fusion.json "
                "stages.global_scale, metrics.json e_tri_pct_by_stage.global_scale)");

  FuseArgs fuse_args;
  CLI::App* fuse = app.add_subcommand("fuse", "fuse a dataset (no truth needed): DIR/fused");
  fuse->add_option("dataset", fuse_args.dataset, "dataset folder (camera/, gpr/, rig.yaml)")
      ->required();
  fuse->add_option("--out", fuse_args.out, "output folder")->required();
  fuse->add_option("--config", fuse_args.config, "fusion options YAML");
  fuse->add_option(
      "--vo-import", fuse_args.vo_import,
      "folder with an external SLAM result (trajectory.tum, points.csv, observations.csv)");

  std::string evaluate_dir;
  CLI::App* evaluate = app.add_subcommand(
      "evaluate", "score RUN_DIR/fused against RUN_DIR/truth: RUN_DIR/metrics.json");
  evaluate->add_option("run_dir", evaluate_dir, "a run folder (dataset/, truth/, fused/)")
      ->required();

  MonteCarloArgs mc;
  CLI::App* montecarlo = app.add_subcommand(
      "montecarlo", "a Monte Carlo study: DIR/trials.jsonl, DIR/summary.json, DIR/summary.md");
  montecarlo->add_option("scenario", mc.scenario,
                         "scenario YAML file (default: built-in paper_bridge)");
  montecarlo->add_option("--trials", mc.trials, "trials per cell")->required();
  montecarlo->add_option("--out", mc.out, "study folder (run again to resume)")->required();
  montecarlo->add_option("--threads", mc.threads, "trials at once (0: one per core)");
  montecarlo->add_option("--seed", mc.seed, "base seed; trial seeds derive from it (default 1)");
  montecarlo->add_option("--shard", mc.shard,
                         "run shard I of N (I/N); default from SLURM_ARRAY_TASK_* when set");
  montecarlo->add_option("--set", mc.sets, "override a scenario key in every trial");
  montecarlo->add_option("--sweep", mc.sweeps, "key=v1,v2,...: a grid cell per value");
  montecarlo->add_option("--vary", mc.varies,
                         "key=uniform(a,b)|normal(m,s)|choice(v1,...): drawn per trial");
  montecarlo->add_flag("--keep-images", mc.keep_images, "keep every trial's images, frame overlays and radargram curtain");
  montecarlo->add_flag("--allow-failures", mc.allow_failures,
                       "exit 0 even when trials failed (they are still counted)");

  MonteCarloArgs ab;
  ab.trials = 20;
  CLI::App* ablation = app.add_subcommand(
      "ablation", "the fusion stage by stage and with the plate size over seeds: DIR/ablation.md");
  ablation->add_option("scenario", ab.scenario,
                       "scenario YAML file (default: built-in paper_bridge)");
  ablation->add_option("--out", ab.out, "study folder (run again to resume)")->required();
  ablation->add_option("--seeds", ab.trials, "number of seeds (default 20)");
  ablation->add_option("--first-seed", ab.seed, "first seed (default 1)");
  ablation->add_option("--set", ab.sets, "override a scenario key");
  ablation->add_option("--threads", ab.threads, "trials at once (0: one per core)");
  ablation->add_option("--shard", ab.shard, "run shard I of N (I/N)");
  ablation->add_flag("--keep-images", ab.keep_images, "keep every trial's images, frame overlays and radargram curtain");
  ablation->add_flag("--allow-failures", ab.allow_failures,
                     "exit 0 even when trials failed (they are still counted)");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge =
      app.add_subcommand("merge", "merge the shards of one study, every trial exactly once");
  merge->add_option("dirs", merge_dirs, "study folders (shards)")->required();
  merge->add_option("--out", merge_out, "merged study folder")->required();

  GateArgs gate_args;
  CLI::App* gate = app.add_subcommand(
      "gate", "check bounds on a study's summary: exit 1, DIR/gate-junit.xml, DIR/gate.md");
  gate->add_option("dir", gate_args.dir, "study folder")->required();
  gate->add_option("--max", gate_args.max, "metric.stat=value: fail above value");
  gate->add_option("--min", gate_args.min, "metric.stat=value: fail below value");

  std::string report_dir;
  CLI::App* report =
      app.add_subcommand("report", "an offline HTML report with PNG figures: DIR/report/");
  report->add_option("dir", report_dir, "study folder or run folder")->required();

  std::string view_dir;
  CLI::App* view = app.add_subcommand(
      "view", "an offline viewer of a run, camera, GPR and 3D in step: RUN_DIR/viewer/");
  view->add_option("run_dir", view_dir, "a run folder (dataset/, fused/; truth/ if any)")
      ->required();

  CLI::App* keys =
      app.add_subcommand("keys", "list every scenario key with its type, default and unit");

  RadargramArgs rg;
  CLI::App* radargram =
      app.add_subcommand("radargram", "a PNG of any DZT file (simulated or field), processed");
  radargram->add_option("dzt", rg.dzt, "GSSI DZT file")->required();
  radargram->add_option("--out", rg.out, "output PNG")->required();
  radargram->add_option("--channel", rg.channel, "channel to show (default 0)");
  radargram->add_option("--time-zero", rg.time_zero,
                        "auto, none, or the sample of time zero (default auto)");
  radargram->add_option("--dewow", rg.dewow_ns,
                        "dewow window, ns (0: off; default: 1.5 periods of the antenna)");
  radargram->add_flag("!--no-bgr", rg.background,
                      "keep the background (do not subtract the mean trace)");
  radargram->add_option("--tpow", rg.tpow, "power gain t^p (0: off; default 1)");
  radargram->add_option("--agc", rg.agc_ns, "automatic gain window, ns (0: off)");
  radargram->add_option("--clip", rg.clip_percentile,
                        "clip amplitudes at this percentile (default 99)");

  if (argc >= 2 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known |= sub->get_name() == word;
    }
    if (word == "help") {
      std::printf("%s", app.help().c_str());
      return 0;
    }
    if (!known) {
      std::fprintf(stderr, "trisense: unknown command '%s'; the commands are: %s\n", word.c_str(),
                   names.c_str());
      return 2;
    }
  }
  mc.command_line = ab.command_line = CommandLine(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (simulate->parsed()) return RunSimulate(sim_args);
  if (run->parsed()) return RunRun(run_args);
  if (fuse->parsed()) return RunFuse(fuse_args);
  if (evaluate->parsed()) return RunEvaluate(evaluate_dir);
  if (ablation->parsed()) return RunAblationCommand(ab);
  if (montecarlo->parsed()) return RunMonteCarloCommand(mc);
  if (merge->parsed()) return RunMergeCommand(merge_dirs, merge_out, CommandLine(argc, argv));
  if (gate->parsed()) return RunGateCommand(gate_args);
  if (report->parsed()) return RunReportCommand(report_dir);
  if (view->parsed()) return RunView(view_dir);
  if (keys->parsed()) return RunKeys();
  if (radargram->parsed()) return RunRadargram(rg);
  return 2;
}
