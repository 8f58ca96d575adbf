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
  std::string scenario;              // empty: the built-in paper_bridge
  std::string out;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;     // key=value
  int threads = 0;
};

int RunSimulate(const SimulateArgs& args);
int RunRun(const SimulateArgs& args);
// Prints the scenario keys as a Markdown table.
int RunKeys();

}  // namespace trisense::eval
