// The results of a fixed set of runs, kept byte for byte: metrics.json and
// every file of fused/ must hash to what tests/eval/results/checksums.txt
// records, their wall times aside (testing::WithoutWallTimes). A refactor
// changes no figure; a change that means to alter results renews the file:
//
//   TRISENSE_RENEW_CHECKSUMS=1 ctest --test-dir build -R eval/results/checksums
//
// and commits it with the change (docs/testing.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/content_hash.h"
#include "core/io/file_util.h"
#include "tests/cli_runner.h"

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;

const fs::path kRecord = fs::path(TRISENSE_SOURCE_DIR) / "tests/eval/results/checksums.txt";

struct Case {
  std::string scenario;
  int seed;
};

// A short straight survey on two seeds, and the paper's three passes (which
// go through every stage: re-sync, plates, the plans' scores in metrics.json).
const Case kCases[] = {{"straight_line", 3}, {"straight_line", 8}, {"paper_bridge", 5}};

// A result file's checksum: its bytes, or a JSON file's text with its wall
// times taken out.
std::string Checksum(const fs::path& file) {
  const std::string text = core::ReadTextFile(file).value();
  if (file.extension() != ".json") return core::HashText(text);
  return core::HashText(testing::WithoutWallTimes(nlohmann::ordered_json::parse(text)).dump(1) +
                        "\n");
}

// "SCENARIO SEED FILE CHECKSUM" for metrics.json and each fused/ file, sorted.
std::vector<std::string> RunChecksums(const Case& c) {
  const fs::path run = testing::TempDir("checksums_" + c.scenario + std::to_string(c.seed));
  const testing::CliResult r =
      testing::RunCli("run " + std::string(TRISENSE_SOURCE_DIR) + "/scenarios/" + c.scenario +
                      ".yaml --seed " + std::to_string(c.seed) + " --out " + run.string());
  EXPECT_EQ(r.code, 0) << r.err;
  std::vector<std::string> files = {"metrics.json"};
  for (const fs::directory_entry& e : fs::directory_iterator(run / "fused"))
    files.push_back("fused/" + e.path().filename().string());
  std::sort(files.begin(), files.end());
  std::vector<std::string> lines;
  for (const std::string& file : files)
    lines.push_back(c.scenario + " " + std::to_string(c.seed) + " " + file + " " +
                    Checksum(run / file));
  return lines;
}

std::vector<std::string> RecordedLines() {
  std::vector<std::string> lines;
  std::istringstream in(core::ReadTextFile(kRecord).value());
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

TEST(ResultsChecksums, FixedRunsGiveTheRecordedResults) {
  std::vector<std::string> lines;
  for (const Case& c : kCases) {
    const std::vector<std::string> run = RunChecksums(c);
    lines.insert(lines.end(), run.begin(), run.end());
  }
  if (std::getenv("TRISENSE_RENEW_CHECKSUMS")) {
    std::ofstream out(kRecord);
    out << "# metrics.json and fused/ of tests/eval/results/checksums_test.cc's runs, wall times\n"
           "# aside; renewed by TRISENSE_RENEW_CHECKSUMS=1 (docs/testing.md)\n";
    for (const std::string& line : lines) out << line << "\n";
    out.close();
    ASSERT_TRUE(out.good()) << kRecord;
    // Renewed: the comparison below then reads back what was written.
    std::printf("renewed %s (%zu files)\n", kRecord.c_str(), lines.size());
  }
  const std::vector<std::string> recorded = RecordedLines();
  std::map<std::string, std::string> want;
  for (const std::string& line : recorded) want[line.substr(0, line.rfind(' '))] = line;
  std::map<std::string, std::string> got;
  for (const std::string& line : lines) got[line.substr(0, line.rfind(' '))] = line;
  for (const auto& [file, line] : want) {
    const auto it = got.find(file);
    if (it == got.end()) {
      ADD_FAILURE() << "no longer written: " << file;
    } else {
      EXPECT_EQ(it->second, line) << "changed: " << file;
    }
  }
  for (const auto& [file, line] : got)
    EXPECT_TRUE(want.count(file)) << "not in " << kRecord << ": " << line;
}

}  // namespace
}  // namespace trisense::eval
