#pragma once
// A scenario simulated once per test program (and tag), into a private temporary folder.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/file_util.h"
#include "sim/dataset/simulate.h"
#include "tests/test_util.h"

namespace trisense::sim {

// `idealised`: the scenario's survey in the idealised world (sim::Idealised),
// for tests of properties the field-like nuisance would blur.
inline std::filesystem::path SimulateOnce(const std::string& scenario, const std::string& tag,
                                          int threads, const std::vector<Override>& overrides = {},
                                          bool idealised = false) {
  static std::map<std::string, std::filesystem::path> done;
  if (done.count(tag)) return done[tag];
  const std::filesystem::path out = testing::TempDir(tag);
  done[tag] = out;
  core::Expected<Scenario> s = LoadScenario(
      std::string(TRISENSE_SOURCE_DIR) + "/scenarios/" + scenario + ".yaml", overrides);
  EXPECT_TRUE(s.ok()) << s.status().message();
  SimulateOptions options;
  options.threads = threads;
  core::Expected<SimulateSummary> summary = Simulate(idealised ? Idealised(*s) : *s, out, options);
  EXPECT_TRUE(summary.ok()) << summary.status().message();
  return out;
}

// The scenario's survey in the idealised world as a resolved scenario file,
// for the command line (`trisense run FILE`).
inline std::string IdealisedScenarioFile(const std::string& scenario) {
  const std::filesystem::path file = testing::TempDir("idealised") / (scenario + ".yaml");
  core::Expected<Scenario> s =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/" + scenario + ".yaml", {});
  EXPECT_TRUE(s.ok()) << s.status().message();
  EXPECT_TRUE(core::WriteTextFile(file, FormatScenario(Idealised(*s))).ok());
  return file.string();
}

// Frees the disk a SimulateOnce tag used (for long studies).
inline void RemoveSimulated(const std::string& tag) {
  std::filesystem::remove_all(testing::TempDir(tag));
}

}  // namespace trisense::sim
