// trisense: simulate, fuse and evaluate encoder-camera-GPR surveys.
// The command line of DESIGN.md section 6. Exit codes: 0 done, 1 a trial or
// check failed (the result is written), 2 bad input or configuration.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/cli/commands.h"
#include "eval/cli/study_commands.h"

namespace {

using namespace trisense::eval;

// The whole command line, for study.json.
std::string CommandLine(int argc, char** argv) {
  std::string line = "trisense";
  for (int i = 1; i < argc; ++i) line += std::string(" ") + argv[i];
  return line;
}

// Each subcommand: its options, and what it runs once parsed (its exit code
// into *code). The arguments live as long as the callback that reads them.

void AddSimulate(CLI::App& app, int* code) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "simulate a survey: DIR/dataset and DIR/truth");
  sub->add_option("scenario", a->scenario, "scenario YAML file")->required();
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_option("--seed", a->seed, "seed (overrides the scenario's)");
  sub->add_option("--set", a->sets, "override a scenario key: --set camera.fps=10");
  sub->add_option("--threads", a->threads, "worker threads (0: all cores)");
  sub->add_flag("--force", a->force, "replace a run already in the folder");
  sub->callback([a, code] { *code = RunSimulate(*a); });
}

void AddRun(CLI::App& app, int* code) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* sub =
      app.add_subcommand("run", "simulate + fuse + evaluate (default scenario: paper_bridge)");
  sub->add_option("scenario", a->scenario, "scenario YAML file (default: built-in paper_bridge)");
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_option("--seed", a->seed, "seed (overrides the scenario's)");
  sub->add_option("--set", a->sets, "override a scenario key: --set encoder.scale_error=0.015");
  sub->add_option("--threads", a->threads, "worker threads (0: all cores)");
  sub->add_flag("--force", a->force, "replace a run already in the folder");
  sub->add_option("--simulated", a->simulated,
                  "fuse and score the survey simulated in this folder (same scenario up to its "
                  "fusion keys) instead of simulating it again");
  sub->add_flag("--global-scale-variant", a->global_scale_variant,
                "also record the ablation's global-scale variant (fusion.json "
                "stages.global_scale, metrics.json e_tri_pct_by_stage.global_scale)");
  sub->add_flag("--discard-images", a->discard_images,
                "write no camera images: the fusion takes them from memory (a study's trials; "
                "dataset/ then cannot be fused again)");
  sub->add_flag("!--no-map", a->map, "make no deck plans (RUN_DIR/map/)");
  sub->callback([a, code] { *code = RunRun(*a); });
}

void AddTexture(CLI::App& app, int* code) {
  auto a = std::make_shared<SimulateArgs>();
  auto frames = std::make_shared<int>(40);
  CLI::App* sub = app.add_subcommand(
      "texture", "the deck texture's statistics on the survey's plate-free frames (no files)");
  sub->add_option("scenario", a->scenario, "scenario YAML file (default: built-in paper_bridge)");
  sub->add_option("--frames", *frames, "plate-free frames measured (default 40)");
  sub->add_option("--seed", a->seed, "seed (overrides the scenario's)");
  sub->add_option("--set", a->sets, "override a scenario key: --set deck.finish=tined");
  sub->add_option("--threads", a->threads, "worker threads (0: all cores)");
  sub->callback([a, frames, code] { *code = RunTexture(*a, *frames); });
}

void AddFuse(CLI::App& app, int* code) {
  auto a = std::make_shared<FuseArgs>();
  CLI::App* sub = app.add_subcommand("fuse", "fuse a dataset (no truth needed): DIR/fused");
  sub->add_option("dataset", a->dataset, "dataset folder (camera/, gpr/, rig.yaml)")->required();
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_option("--config", a->config, "fusion options YAML");
  sub->add_option(
      "--vo-import", a->vo_import,
      "folder with an external SLAM result (trajectory.tum, points.csv, observations.csv)");
  sub->callback([a, code] { *code = RunFuse(*a); });
}

// A subcommand of one required folder argument, run by `run(folder)`.
void AddFolderCommand(CLI::App& app, const char* name, const char* what, const char* arg,
                      const char* arg_what, int (*run)(const std::string&), int* code) {
  auto dir = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(name, what);
  sub->add_option(arg, *dir, arg_what)->required();
  sub->callback([dir, run, code] { *code = run(*dir); });
}

// What montecarlo and ablation share: the scenario, the study folder, the
// trials at once, and what is kept and how failures exit.
void AddStudyOptions(CLI::App* sub, MonteCarloArgs& a) {
  sub->add_option("scenario", a.scenario, "scenario YAML file (default: built-in paper_bridge)");
  sub->add_option("--out", a.out, "study folder (run again to resume)")->required();
  sub->add_option("--threads", a.threads, "trials at once (0: one per core)");
  sub->add_flag("--keep-images", a.keep_images,
                "keep every trial's images, frame overlays and radargram curtain");
  sub->add_flag("--allow-failures", a.allow_failures,
                "exit 0 even when trials failed (they are still counted)");
}

void AddMonteCarlo(CLI::App& app, const std::string& command_line, int* code) {
  auto a = std::make_shared<MonteCarloArgs>();
  a->command_line = command_line;
  CLI::App* sub = app.add_subcommand(
      "montecarlo", "a Monte Carlo study: DIR/trials.jsonl, DIR/summary.json, DIR/summary.md");
  AddStudyOptions(sub, *a);
  sub->add_option("--trials", a->trials, "trials per cell")->required();
  sub->add_option("--seed", a->seed, "base seed; trial seeds derive from it (default 1)");
  sub->add_option("--shard", a->shard,
                  "run shard I of N (I/N); default from SLURM_ARRAY_TASK_* when set");
  sub->add_option("--set", a->sets, "override a scenario key in every trial");
  sub->add_option("--sweep", a->sweeps, "key=v1,v2,...: a grid cell per value");
  sub->add_option("--vary", a->varies,
                  "key=uniform(a,b)|normal(m,s)|choice(v1,...): drawn per trial");
  sub->callback([a, code] { *code = RunMonteCarloCommand(*a); });
}

void AddAblation(CLI::App& app, const std::string& command_line, int* code) {
  auto a = std::make_shared<MonteCarloArgs>();
  a->trials = 20;
  a->command_line = command_line;
  CLI::App* sub = app.add_subcommand(
      "ablation", "the fusion stage by stage and with the plate size over seeds: DIR/ablation.md");
  AddStudyOptions(sub, *a);
  sub->add_option("--seeds", a->trials, "number of seeds (default 20)");
  sub->add_option("--first-seed", a->seed, "first seed (default 1)");
  sub->add_option("--set", a->sets, "override a scenario key");
  sub->add_option("--shard", a->shard, "run shard I of N (I/N)");
  sub->callback([a, code] { *code = RunAblationCommand(*a); });
}

void AddMerge(CLI::App& app, const std::string& command_line, int* code) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* sub =
      app.add_subcommand("merge", "merge the shards of one study, every trial exactly once");
  sub->add_option("dirs", *dirs, "study folders (shards)")->required();
  sub->add_option("--out", *out, "merged study folder")->required();
  sub->callback(
      [dirs, out, command_line, code] { *code = RunMergeCommand(*dirs, *out, command_line); });
}

void AddGate(CLI::App& app, int* code) {
  auto a = std::make_shared<GateArgs>();
  CLI::App* sub = app.add_subcommand(
      "gate", "check bounds on a study's summary: exit 1, DIR/gate-junit.xml, DIR/gate.md");
  sub->add_option("dir", a->dir, "study folder")->required();
  sub->add_option("--max", a->max, "metric.stat=value: fail above value");
  sub->add_option("--min", a->min, "metric.stat=value: fail below value");
  sub->callback([a, code] { *code = RunGateCommand(*a); });
}

void AddMap(CLI::App& app, int* code) {
  auto a = std::make_shared<MapArgs>();
  CLI::App* sub = app.add_subcommand(
      "map", "the deck plans of a run: RUN_DIR/map/ (surface and GPR plans, picks, map.json)");
  sub->add_option("run_dir", a->run_dir, "a run folder (dataset/, fused/; truth/ to score)")
      ->required();
  sub->add_option("--mm-per-px", a->mm_per_px,
                  "the surface plan's pixel spacing, mm (default: the camera's ground sampling)");
  sub->callback([a, code] { *code = RunMap(*a); });
}

void AddRadargram(CLI::App& app, int* code) {
  auto a = std::make_shared<RadargramArgs>();
  CLI::App* sub =
      app.add_subcommand("radargram", "a PNG of any DZT file (simulated or field), processed");
  sub->add_option("dzt", a->dzt, "GSSI DZT file")->required();
  sub->add_option("--out", a->out, "output PNG")->required();
  sub->add_option("--channel", a->channel, "channel to show (default 0)");
  sub->add_option("--time-zero", a->time_zero,
                  "auto, none, or the sample of time zero (default auto)");
  sub->add_option("--dewow", a->dewow_ns,
                  "dewow window, ns (0: off; default: 1.5 periods of the antenna)");
  sub->add_flag("!--no-bgr", a->background, "keep the background (do not subtract the mean trace)");
  sub->add_option("--tpow", a->tpow, "power gain t^p (0: off; default 1)");
  sub->add_option("--agc", a->agc_ns, "automatic gain window, ns (0: off)");
  sub->add_option("--clip", a->clip_percentile, "clip amplitudes at this percentile (default 99)");
  sub->callback([a, code] { *code = RunRadargram(*a); });
}

// An unknown first word: one line naming the commands (CLI11 would take it
// for an extra positional); `help` prints the help.
std::optional<int> CheckCommandWord(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return std::nullopt;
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
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trisense: encoder-camera-GPR tri-sensor mapping bench"};
  app.require_subcommand(1);
  app.set_version_flag("--version", TRISENSE_VERSION_STRING);
  const std::string command_line = CommandLine(argc, argv);
  int code = 2;
  AddSimulate(app, &code);
  AddRun(app, &code);
  AddFuse(app, &code);
  AddTexture(app, &code);
  AddFolderCommand(app, "evaluate",
                   "score RUN_DIR/fused against RUN_DIR/truth: RUN_DIR/metrics.json", "run_dir",
                   "a run folder (dataset/, truth/, fused/)", RunEvaluate, &code);
  AddMonteCarlo(app, command_line, &code);
  AddAblation(app, command_line, &code);
  AddMerge(app, command_line, &code);
  AddGate(app, &code);
  AddFolderCommand(app, "report", "an offline HTML report with PNG figures: DIR/report/", "dir",
                   "study folder or run folder", RunReportCommand, &code);
  AddFolderCommand(app, "view",
                   "an offline viewer of a run, camera, GPR and 3D in step: RUN_DIR/viewer/",
                   "run_dir", "a run folder (dataset/, fused/; truth/ if any)", RunView, &code);
  app.add_subcommand("keys", "list every scenario key with its type, default and unit")
      ->callback([&code] { code = RunKeys(); });
  AddRadargram(app, &code);
  AddMap(app, &code);
  if (const std::optional<int> word = CheckCommandWord(app, argc, argv)) return *word;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int exit = app.exit(e);
    return exit == 0 ? 0 : 2;
  }
  return code;
}
