// trisense: simulate, fuse and evaluate encoder-camera-GPR surveys.
// The command line of DESIGN.md section 6. Exit codes: 0 done, 1 a trial or
// check failed (the result is written), 2 bad input or configuration.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "eval/cli/commands.h"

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

  AblationArgs ab;
  CLI::App* ablation = app.add_subcommand(
      "ablation", "the fusion's stages and the plate size over seeds: DIR/ablation.md");
  ablation->add_option("scenario", ab.scenario,
                       "scenario YAML file (default: built-in paper_bridge)");
  ablation->add_option("--out", ab.out, "output folder")->required();
  ablation->add_option("--seeds", ab.seeds, "number of seeds (default 20)");
  ablation->add_option("--first-seed", ab.first_seed, "first seed (default 1)");
  ablation->add_option("--set", ab.sets, "override a scenario key");
  ablation->add_option("--threads", ab.threads, "simulation threads (0: all cores)");
  ablation->add_flag("--keep-images", ab.keep_images, "keep the rendered images of every seed");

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
  if (keys->parsed()) return RunKeys();
  if (radargram->parsed()) return RunRadargram(rg);
  return 2;
}
