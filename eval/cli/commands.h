#pragma once
// The trisense subcommands; each returns the process exit code and prints
// errors to stderr as one line.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trisense_version.h"

#define TRISENSE_VERSION_STRING TRISENSE_VERSION

namespace trisense::eval {

struct SimulateArgs {
  std::string scenario;  // empty: the built-in paper_bridge
  std::string out;
  std::optional<std::string> seed;  // checked by sim::ParseSeed
  std::vector<std::string> sets;    // key=value
  int threads = 0;
  bool force = false;  // replace a run already in `out`
  // run only: a folder `simulate` wrote for this scenario (fusion keys aside),
  // whose dataset/ and truth/ are linked into `out` instead of simulated again.
  std::string simulated;
  // run only: record the ablation's global-scale variant in fusion.json.
  bool global_scale_variant = false;
  // run only: no camera images written; the fusion takes them from memory.
  bool discard_images = false;
  // run only: the deck plans (RUN_DIR/map/), scored into metrics.json.
  bool map = true;
};

int RunSimulate(const SimulateArgs& args);
int RunRun(const SimulateArgs& args);
// Prints the texture statistics of the survey's plate-free frames (at most
// `frames` of them) as a Markdown table row.
int RunTexture(const SimulateArgs& args, int frames);
// Prints the scenario keys as a Markdown table.
int RunKeys();

struct FuseArgs {
  std::string dataset;
  std::string out;
  std::string config;     // fusion options YAML (optional)
  std::string vo_import;  // external SLAM result folder (optional)
};
int RunFuse(const FuseArgs& args);
// RUN_DIR/metrics.json from RUN_DIR/fused and RUN_DIR/truth.
int RunEvaluate(const std::string& run_dir);
struct MapArgs {
  std::string run_dir;
  double mm_per_px = 0.0;  // 0: the camera's ground sampling
};
// RUN_DIR/map/: the deck plans, from dataset/ and fused/; scored into
// map.json and metrics.json when RUN_DIR has the truth.
int RunMap(const MapArgs& args);
// RUN_DIR/viewer/: the synchronised camera, GPR and world views.
int RunView(const std::string& run_dir);

struct RadargramArgs {
  std::string dzt;
  std::string out;
  int channel = 0;
  std::string time_zero = "auto";  // auto, none, or a sample index
  std::optional<double> dewow_ns;  // unset: from the antenna's frequency; 0: off
  bool background = true;          // subtract the mean trace
  double tpow = 1.0;               // 0: off
  double agc_ns = 0.0;             // 0: off
  double clip_percentile = 99.0;
};
int RunRadargram(const RadargramArgs& args);

}  // namespace trisense::eval
