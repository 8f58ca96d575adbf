#pragma once
// The ablation study of issue 5 on one scenario and a range of seeds: for
// each seed, simulate, fuse (stage by stage: global scale, local scale,
// + optimisation, + re-sync) and fuse again with the plate size, score all
// against truth, and tabulate median and p95 of e_tri_pct per variant with
// the wheel alone beside them. One command: `trisense ablation`.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/io/status.h"
#include "sim/scenario/scenario.h"

namespace trisense::eval {

struct AblationOptions {
  std::string scenario;  // empty: the built-in paper_bridge
  std::vector<sim::Override> overrides;
  std::uint64_t first_seed = 1;
  int seeds = 20;
  int threads = 0;           // for the simulation
  bool keep_images = false;  // the images take most of the disk
  std::function<void(const std::string&)> log;
};

// Writes DIR/ablation.csv (one row per seed) and DIR/ablation.md (the table);
// returns the table's Markdown.
core::Expected<std::string> RunAblation(const std::filesystem::path& out_dir,
                                        const AblationOptions& options);

}  // namespace trisense::eval
