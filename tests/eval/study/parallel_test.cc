// The GNU parallel recipe of docs/studies.md (eval/study/montecarlo_parallel.sh)
// on this machine as parallel's host ":" (--sshlogin :): a 4-trial study in
// two shards, merged, gives the trials of the same study run in one
// process, each exactly once; and the docs show the script that is tested.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "core/io/file_util.h"
#include "tests/cli_runner.h"
#include "tests/doc_util.h"
#include "tests/eval/study/study_results.h"

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;

const std::string kScript = std::string(TRISENSE_SOURCE_DIR) + "/eval/study/montecarlo_parallel.sh";

TEST(Parallel, ShardsOnLocalhostMergeIntoTheLocalStudy) {
  const fs::path root = testing::TempDir("parallel");
  const std::string scenario = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml";
  const std::string cmd = "HOSTS=: SHARDS=2 TRISENSE=" + std::string(TRISENSE_CLI) + " " + kScript +
                          " " + (root / "study").string() + " 4 " + scenario +
                          " --seed 11 --threads 1 >" + (root / "parallel.out").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << core::ReadTextFile(root / "parallel.out").value();
  for (int shard = 0; shard < 2; ++shard)
    EXPECT_TRUE(fs::exists(root / "study" / ("shard_" + std::to_string(shard)) / "study.json"));
  const testing::CliResult local =
      testing::RunCli("montecarlo " + scenario + " --trials 4 --seed 11 --threads 2 --out " +
                      (root / "local").string());
  ASSERT_EQ(local.code, 0) << local.err;
  const auto merged = StudyResults(root / "study" / "all");
  EXPECT_EQ(merged.size(), 4u);
  EXPECT_EQ(merged, StudyResults(root / "local"));
}

TEST(Parallel, AMissingArgumentIsRefused) {
  const fs::path root = testing::TempDir("parallel_usage");
  const std::string cmd = kScript + " " + (root / "study").string() + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(fs::exists(root / "study"));
}

TEST(Parallel, TheDocsShowTheScriptThatIsTested) {
  testing::ExpectDocShowsScript(std::string(TRISENSE_SOURCE_DIR) + "/docs/studies.md", kScript);
}

}  // namespace
}  // namespace trisense::eval
