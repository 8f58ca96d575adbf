// `trisense montecarlo`, `merge`, `gate` and `report` end to end on
// straight_line, as a user or CI would run them: the same per-trial results
// for any thread count, sharding or interruption; failed trials counted;
// resumes and refusals; the gate's verdicts; an offline report.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include "core/io/image.h"
#include "eval/study/trial_log.h"
#include "tests/cli_runner.h"
#include "tests/eval/study/study_results.h"

extern char** environ;

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using testing::RunCli;

// straight_line without its gates: block, so the gate tests below hold only
// the bounds they give.
std::string StraightWithoutGates() {
  static const std::string path = [] {
    std::string text =
        core::ReadTextFile(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml")
            .value();
    text = text.substr(0, text.find("\ngates:") + 1);
    const fs::path file = testing::TempDir("mc_scenario") / "straight_line.yaml";
    EXPECT_TRUE(core::WriteTextFile(file, text).ok());
    return file.string();
  }();
  return path;
}

const std::string kStudy = "montecarlo STRAIGHT --trials 4 --seed 11";

// The study command with its scenario file filled in.
std::string Study(const std::string& more) {
  std::string cmd = kStudy;
  cmd.replace(cmd.find("STRAIGHT"), 8, StraightWithoutGates());
  return cmd + " " + more;
}

const fs::path& Reference() {
  static const fs::path dir = [] {
    const fs::path d = testing::TempDir("mc_reference") / "study";
    const testing::CliResult r = RunCli(Study("--threads 2 --out " + d.string()));
    EXPECT_EQ(r.code, 0) << r.err;
    return d;
  }();
  return dir;
}

TEST(MonteCarlo, WritesOneLinePerTrialAndASummary) {
  const std::map<int, json> ref = StudyResults(Reference());
  ASSERT_EQ(ref.size(), 4u);
  std::set<std::uint64_t> seeds;
  for (const auto& [t, j] : ref) {
    EXPECT_EQ(j["status"], "ok") << j["reason"];
    EXPECT_EQ(j["cell"], 0);
    seeds.insert(j["seed"].get<std::uint64_t>());
    EXPECT_TRUE(j["metrics"]["e_tri_pct"].is_number());
  }
  EXPECT_EQ(seeds.size(), 4u);
  const TrialLog log = ReadTrialLog(Reference() / "trials.jsonl").value();
  for (const TrialRecord& r : log.records) {
    EXPECT_GT(r.wall_s, 0.5);
    EXPECT_GT(r.rss_mb, 20.0);  // a real process's peak memory, not the study's
  }
  const json summary = testing::ReadJsonFile(Reference() / "summary.json");
  EXPECT_EQ(summary["trials"], 4);
  EXPECT_DOUBLE_EQ(summary["success_rate"].get<double>(), 1.0);
  const json study = testing::ReadJsonFile(Reference() / "study.json");
  EXPECT_NE(study["command"].get<std::string>().find("--trials 4"), std::string::npos);
  EXPECT_EQ(study["trials_total"], 4);
  EXPECT_FALSE(study["identity"]["scenario"].get<std::string>().empty());
  EXPECT_TRUE(fs::exists(Reference() / "summary.md"));
  // The images are gone unless --keep-images; the rest of each trial stays.
  EXPECT_FALSE(fs::exists(Reference() / "trials/000000/dataset/camera/images"));
  EXPECT_TRUE(fs::exists(Reference() / "trials/000000/fused/tssm.csv"));
}

TEST(MonteCarlo, ShardsMergedGiveTheSameTrials) {
  const fs::path root = testing::TempDir("mc_shards");
  for (int i = 0; i < 2; ++i) {
    const testing::CliResult r = RunCli(Study("--threads 1 --shard " + std::to_string(i) +
                                              "/2 --out " + (root / std::to_string(i)).string()));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(StudyResults(root / std::to_string(i)).size(), 2u);
  }
  // Slurm's array variables stand for --shard.
  const testing::CliResult slurm =
      RunCli(Study("--threads 1 --out " + (root / "slurm").string()),
             "SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_TASK_MIN=6");
  ASSERT_EQ(slurm.code, 0) << slurm.err;
  EXPECT_EQ(testing::ReadJsonFile(root / "slurm/study.json")["shard"]["index"], 1);
  const testing::CliResult m =
      RunCli("merge " + (root / "0").string() + " " + (root / "slurm").string() + " --out " +
             (root / "merged").string());
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(StudyResults(root / "merged"), StudyResults(Reference()));
  EXPECT_TRUE(fs::exists(root / "merged/trials/000001/fused/tssm.csv"));  // linked

  // Missing, doubled and foreign trials are refused, naming them.
  testing::CliResult bad =
      RunCli("merge " + (root / "0").string() + " --out " + (root / "m2").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("2 of 4 trials missing: 1, 3"), std::string::npos) << bad.err;
  bad = RunCli("merge " + (root / "0").string() + " " + (root / "1").string() + " " +
               (root / "slurm").string() + " --out " + (root / "m3").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("trials in more than one folder: 1, 3"), std::string::npos) << bad.err;
  bad = RunCli("merge " + (root / "0").string() + " " + Reference().string() + "/../x --out " +
               (root / "m4").string());
  EXPECT_EQ(bad.code, 2);
}

// Starts the study in the background and kills it (SIGKILL, no chance to
// clean up) once it has finished its first trial.
void KillAfterFirstTrial(const fs::path& out) {
  std::vector<std::string> words = {TRISENSE_CLI};
  std::istringstream ss(Study("--threads 1 --out " + out.string()));
  for (std::string w; ss >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(out / "trials.jsonl");
    std::string line;
    if (std::getline(in, line) && !line.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  posix_spawn_file_actions_destroy(&actions);
}

TEST(MonteCarlo, AKilledStudyResumesWithEveryTrialOnce) {
  const fs::path out = testing::TempDir("mc_killed") / "study";
  KillAfterFirstTrial(out);
  const TrialLog partial = ReadTrialLog(out / "trials.jsonl").value();
  EXPECT_FALSE(partial.torn_tail);
  ASSERT_GE(partial.records.size(), 1u);
  ASSERT_LT(partial.records.size(), 4u) << "the study finished before it was killed";
  const testing::CliResult again = RunCli(Study("--threads 1 --out " + out.string()));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find(std::to_string(partial.records.size()) + " resumed"), std::string::npos)
      << again.err;
  EXPECT_EQ(StudyResults(out),
            StudyResults(Reference()));  // threads 1, killed, resumed == threads 2
  // Once more: nothing left to run, nothing appended.
  const testing::CliResult done = RunCli(Study("--threads 1 --out " + out.string()));
  EXPECT_EQ(done.code, 0);
  EXPECT_NE(done.err.find("(0 run now, 4 resumed)"), std::string::npos) << done.err;
  EXPECT_EQ(ReadTrialLog(out / "trials.jsonl").value().records.size(), 4u);
  // Another study into the same folder is refused, naming what differs.
  const testing::CliResult other =
      RunCli(Study("--threads 1 --set camera.fps=6 --out " + out.string()));
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds another study (its set differs)"), std::string::npos)
      << other.err;
  EXPECT_EQ(std::count(other.err.begin(), other.err.end(), '\n'), 1);
}

TEST(MonteCarlo, AFailedTrialIsAResultThatCounts) {
  const fs::path out = testing::TempDir("mc_failed") / "study";
  const std::string cmd = "montecarlo " + std::string(TRISENSE_SOURCE_DIR) +
                          "/scenarios/straight_line.yaml --trials 1 --threads 2 --sweep "
                          "landmarks.1.y_m=0,-1.2 --out " +
                          out.string();
  const testing::CliResult r = RunCli(cmd);
  EXPECT_EQ(r.code, 1) << r.err;
  const json s = testing::ReadJsonFile(out / "summary.json");
  EXPECT_EQ(s["trials"], 2);
  EXPECT_EQ(s["failed"], 1);
  const json& bad = s["cells"][1];
  EXPECT_EQ(bad["label"], "landmarks.1.y_m=-1.2");
  EXPECT_EQ(bad["failed"], 1);
  EXPECT_EQ(bad["metrics"]["e_tri_pct"]["median"], "inf");
  EXPECT_EQ(bad["failure_reasons"][0]["count"], 1);
  EXPECT_FALSE(bad["failure_reasons"][0]["reason"].get<std::string>().empty());
  EXPECT_NE(r.out.find("Failures:"), std::string::npos) << r.out;
  EXPECT_EQ(RunCli(cmd + " --allow-failures").code, 0);
  // The gate sees the failure.
  const testing::CliResult g = RunCli("gate " + out.string() + " --min success_rate=0.99");
  EXPECT_EQ(g.code, 1);
  EXPECT_NE(g.out.find("| `success_rate >= 0.99` | landmarks.1.y_m=-1.2 | 0 | **FAIL** |"),
            std::string::npos)
      << g.out;
}

// A sweep over fusion keys alone fuses the same surveys in every cell: each
// replicate is simulated once (DIR/simulated/NNNNNN) and its trials link to
// it, with the same results as a study that simulates every cell (here
// forced by a one-value sweep of a simulation key; its trials hold their
// images in memory, so their datasets' hashes are the held images').
TEST(MonteCarlo, AFusionOnlySweepSimulatesEachSurveyOnce) {
  const fs::path root = testing::TempDir("mc_fusion_sweep");
  const std::string study = "montecarlo " + StraightWithoutGates() +
                            " --trials 2 --seed 11 --threads 2 --set camera.width_px=320 --set "
                            "camera.height_px=240 --sweep fusion.optimize.max_resync_rounds=0,3";
  testing::CliResult r = RunCli(study + " --out " + (root / "shared").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunCli(study + " --sweep deck.eps_r=7 --out " + (root / "per_cell").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(root / "per_cell/simulated"));
  int surveys = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(root / "shared/simulated")) {
    ++surveys;
    EXPECT_TRUE(fs::exists(e.path() / "simulated.ok")) << e.path();
    EXPECT_FALSE(fs::exists(e.path() / "dataset/camera/images")) << "images kept: " << e.path();
  }
  EXPECT_EQ(surveys, 2);
  const std::map<int, json> shared = StudyResults(root / "shared");
  const std::map<int, json> per_cell = StudyResults(root / "per_cell");
  ASSERT_EQ(shared.size(), 4u);
  ASSERT_EQ(per_cell.size(), 4u);
  for (const auto& [trial, j] : shared) {
    EXPECT_EQ(j["status"], "ok") << j["reason"];
    EXPECT_EQ(j["seed"], per_cell.at(trial)["seed"]);
    json a = j["metrics"], b = per_cell.at(trial)["metrics"];
    EXPECT_NE(a["provenance"]["dataset_hash"], b["provenance"]["dataset_hash"]);
    for (json* m : {&a, &b}) {
      (*m)["provenance"].erase("dataset_hash");
      (*m)["provenance"].erase("truth_hash");
    }
    EXPECT_EQ(a, b) << "trial " << trial;
  }
  // Trials 0 and 2 (replicate 0 of each cell) fused one survey.
  const fs::path t0 = root / "shared/trials/000000", t2 = root / "shared/trials/000002";
  EXPECT_TRUE(fs::is_symlink(t0 / "dataset"));
  EXPECT_EQ(fs::canonical(t0 / "dataset"), fs::canonical(t2 / "dataset"));
  EXPECT_EQ(shared.at(0)["metrics"]["provenance"]["dataset_hash"],
            shared.at(2)["metrics"]["provenance"]["dataset_hash"]);
  EXPECT_NE(shared.at(0)["metrics"]["e_tri_m"], shared.at(2)["metrics"]["e_tri_m"]);
  // Resumed: nothing to run, no survey simulated again.
  r = RunCli(study + " --out " + (root / "shared").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("(0 run now, 4 resumed)"), std::string::npos) << r.err;
  // `run --simulated` refuses a survey of another scenario.
  r = RunCli("run " + StraightWithoutGates() + " --seed 1 --simulated " +
             (root / "shared/simulated/000000").string() + " --out " + (root / "other").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("simulated another survey"), std::string::npos) << r.err;
}

TEST(Gate, VerdictsAsExitCodesJunitAndMarkdown) {
  const std::string dir = Reference().string();
  testing::CliResult r = RunCli("gate " + dir + " --max e_tri_pct.p95=0.001 --min success_rate=1");
  EXPECT_EQ(r.code, 1) << r.err;
  std::string xml = core::ReadTextFile(Reference() / "gate-junit.xml").value();
  EXPECT_NE(xml.find("tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"measured "), std::string::npos) << xml;
  EXPECT_NE(core::ReadTextFile(Reference() / "gate.md").value().find("FAILED"), std::string::npos);
  r = RunCli("gate " + dir +
             " --max e_tri_pct.p95=5 --max ate_gpr_m.rmse.median=0.5 --min success_rate=1");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  xml = core::ReadTextFile(Reference() / "gate-junit.xml").value();
  EXPECT_NE(xml.find("tests=\"3\" failures=\"0\""), std::string::npos) << xml;
  EXPECT_EQ(xml.find("<failure"), std::string::npos);
  r = RunCli("gate " + dir + " --max e_tri.p95=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("e_tri.p95: no such statistic"), std::string::npos) << r.err;
  EXPECT_EQ(RunCli("gate " + dir).code, 2);  // no bounds at all
}

// Whether an image has content: more than a few distinct grey levels and
// pixels away from the background.
bool NotBlank(const fs::path& png) {
  const core::ImageRgb8 img = core::ReadPng(png).value();
  std::set<int> levels;
  size_t ink = 0;
  for (size_t i = 0; i < img.data.size(); i += 3) {
    levels.insert(img.data[i] + 256 * img.data[i + 1] + 65536 * img.data[i + 2]);
    ink += img.data[i] < 200 || img.data[i + 1] < 200 || img.data[i + 2] < 200;
  }
  return levels.size() > 8 && ink > img.data.size() / 3 / 100;
}

void ExpectOfflineReport(const fs::path& report) {
  const std::string html = core::ReadTextFile(report / "index.html").value();
  EXPECT_FALSE(std::regex_search(
      html, std::regex("(src|href)\\s*=\\s*[\"']?\\s*(https?:)?//", std::regex::icase)))
      << "the report loads something from the network";
  const std::regex asset("(src|href)=\"([^\"]+)\"");
  int assets = 0, pngs = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), asset);
       it != std::sregex_iterator(); ++it) {
    const fs::path file = report / (*it)[2].str();
    ++assets;
    EXPECT_TRUE(fs::exists(file)) << file;
    if (file.extension() == ".png") {
      ++pngs;
      EXPECT_TRUE(NotBlank(file)) << file;
    }
  }
  EXPECT_GE(pngs, 3);
  EXPECT_GE(assets, pngs + 2);  // uPlot's script and style beside the page
}

TEST(Report, StudyAndRunReportsAreOfflineWithFigures) {
  testing::CliResult r = RunCli("report " + Reference().string());
  ASSERT_EQ(r.code, 0) << r.err;
  ExpectOfflineReport(Reference() / "report");
  EXPECT_TRUE(fs::exists(Reference() / "report/errors.png"));
  EXPECT_TRUE(fs::exists(Reference() / "report/trial_radargram.png"));
  const std::string html = core::ReadTextFile(Reference() / "report/index.html").value();
  EXPECT_NE(html.find("new uPlot("), std::string::npos);
  r = RunCli("report " + (Reference() / "trials/000002").string());
  ASSERT_EQ(r.code, 0) << r.err;
  ExpectOfflineReport(Reference() / "trials/000002/report");
  EXPECT_NE(
      core::ReadTextFile(Reference() / "trials/000002/report/index.html").value().find("Table I"),
      std::string::npos);
  EXPECT_EQ(RunCli("report " + testing::TempDir("empty").string()).code, 2);
}

}  // namespace
}  // namespace trisense::eval
