#pragma once
// The study subcommands of DESIGN.md section 6: montecarlo, merge, gate and
// report. Each returns the process exit code (0 done, 1 trials or bounds
// failed, 2 bad input) and prints errors to stderr as one line.

#include <string>
#include <vector>

namespace trisense::eval {

struct MonteCarloArgs {
  std::string scenario;  // empty: the built-in paper_bridge
  std::string out;
  int trials = 0;
  int threads = 0;
  std::string seed = "1";
  std::string shard;  // "I/N"; empty: from Slurm's array variables, else 0/1
  std::vector<std::string> sets, sweeps, varies;
  bool keep_images = false;
  bool allow_failures = false;  // exit 0 even when trials failed
  std::string command_line;
};
int RunMonteCarloCommand(const MonteCarloArgs& args);
// The ablation: `trials` seeds from `seed` on, consecutive; sweeps and
// draws are not taken.
int RunAblationCommand(const MonteCarloArgs& args);

int RunMergeCommand(const std::vector<std::string>& dirs, const std::string& out,
                    const std::string& command_line);

struct GateArgs {
  std::string dir;
  std::vector<std::string> max, min;
};
int RunGateCommand(const GateArgs& args);

// A study folder (study.json) or a run folder (metrics.json).
int RunReportCommand(const std::string& dir);

}  // namespace trisense::eval
