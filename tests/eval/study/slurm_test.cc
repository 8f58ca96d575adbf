// The Slurm array job of docs/studies.md on a real Slurm: a one-node cluster on
// loopback (Debian's slurm-wlm and munge, started by slurm_cluster.sh with
// its state in a temporary folder, stopped by PID at the end) runs a 4-trial
// study as 2 array tasks; merged, the shards equal the same study run here.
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

const std::string kScript = std::string(TRISENSE_SOURCE_DIR) + "/eval/study/montecarlo.sbatch";
const std::string kCluster =
    std::string(TRISENSE_SOURCE_DIR) + "/tests/eval/study/slurm_cluster.sh";

// Stops the cluster however the test ends.
class Cluster {
 public:
  explicit Cluster(fs::path dir) : dir_(std::move(dir)) {
    started_ = std::system((kCluster + " start " + dir_.string()).c_str()) == 0;
  }
  ~Cluster() { std::system((kCluster + " stop " + dir_.string()).c_str()); }
  bool started() const { return started_; }
  std::string Env() const { return "SLURM_CONF=" + (dir_ / "slurm.conf").string(); }

 private:
  fs::path dir_;
  bool started_ = false;
};

TEST(Slurm, ArrayJobShardsMergeIntoTheLocalStudy) {
  const fs::path root = testing::TempDir("slurm");
  const Cluster cluster(root / "cluster");
  ASSERT_TRUE(cluster.started()) << "see " << root / "cluster";
  const std::string scenario = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml";
  const std::string submit =
      cluster.Env() + " sbatch --wait --array=0-1 --cpus-per-task=1 --chdir=" + root.string() +
      " --export=ALL,STUDY=" + (root / "study").string() +
      ",TRIALS=4,SEED=11,SCENARIO=" + scenario + ",TRISENSE=" + TRISENSE_CLI + " " + kScript +
      " >" + (root / "sbatch.out").string() + " 2>&1";
  ASSERT_EQ(std::system(submit.c_str()), 0) << core::ReadTextFile(root / "sbatch.out").value();
  for (int task = 0; task < 2; ++task) {
    const nlohmann::ordered_json study =
        testing::ReadJsonFile(root / "study" / ("shard_" + std::to_string(task)) / "study.json");
    EXPECT_EQ(study["shard"]["index"], task);
    EXPECT_EQ(study["shard"]["count"], 2);
  }
  const testing::CliResult merged =
      testing::RunCli("merge " + (root / "study/shard_0").string() + " " +
                      (root / "study/shard_1").string() + " --out " + (root / "merged").string());
  ASSERT_EQ(merged.code, 0) << merged.err;
  const testing::CliResult local =
      testing::RunCli("montecarlo " + scenario + " --trials 4 --seed 11 --threads 2 --out " +
                      (root / "local").string());
  ASSERT_EQ(local.code, 0) << local.err;
  const auto slurm_results = StudyResults(root / "merged");
  EXPECT_EQ(slurm_results.size(), 4u);
  EXPECT_EQ(slurm_results, StudyResults(root / "local"));
}

TEST(Slurm, TheDocsShowTheScriptThatIsTested) {
  testing::ExpectDocShowsScript(std::string(TRISENSE_SOURCE_DIR) + "/docs/studies.md", kScript);
}

}  // namespace
}  // namespace trisense::eval
