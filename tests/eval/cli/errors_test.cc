// The command line's contract for bad input: one line on stderr naming the
// file, key or value, exit code 2, and nothing half-written left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/io/file_util.h"
#include "tests/test_util.h"

namespace trisense::eval {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string err;
};

Result RunCli(const std::string& args) {
  const fs::path err_file = testing::TempDir("cli_err") / "stderr.txt";
  const std::string cmd =
      std::string(TRISENSE_CLI) + " " + args + " 2>" + err_file.string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  return {WEXITSTATUS(status), core::ReadTextFile(err_file).value()};
}

fs::path WriteScenario(const std::string& name, const std::string& text) {
  const fs::path path = testing::TempDir("cli_scenarios_" + name) / (name + ".yaml");
  EXPECT_TRUE(core::WriteTextFile(path, text).ok());
  return path;
}

const std::string kPlates =
    "landmarks:\n  - {x_m: 2.0, y_m: 0.0, yaw_deg: 0.0, length_m: 0.3, width_m: 0.6}\n";

void ExpectOneLineError(const Result& r, const std::string& needle) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line:\n" << r.err;
}

TEST(CliErrors, UnknownKeyInFile) {
  const fs::path file = WriteScenario("unknown", kPlates + "camera:\n  fsp: 5\n");
  const fs::path out = testing::TempDir("cli_out_unknown") / "run";
  const Result r = RunCli("simulate " + file.string() + " --out " + out.string());
  ExpectOneLineError(r, file.string() + ":4: camera.fsp: unknown key");
  EXPECT_FALSE(fs::exists(out / "dataset"));
  EXPECT_FALSE(fs::exists(out / "truth"));
}

TEST(CliErrors, WrongTypeOutOfRangeAndGeometry) {
  const fs::path out = testing::TempDir("cli_out_range") / "run";
  ExpectOneLineError(
      RunCli("simulate " + WriteScenario("type", kPlates + "camera:\n  fps: fast\n").string() +
             " --out " + out.string()),
      "camera.fps: expected a number");
  ExpectOneLineError(
      RunCli("simulate " + WriteScenario("fps", kPlates + "camera:\n  fps: 0\n").string() +
             " --out " + out.string()),
      "camera.fps: must be");
  ExpectOneLineError(
      RunCli("simulate " + WriteScenario("below", kPlates + "camera:\n  height_m: -1\n").string() +
             " --out " + out.string()),
      "camera.height_m");
  ExpectOneLineError(
      RunCli(
          "simulate " +
          WriteScenario(
              "off", "landmarks:\n  - {x_m: 50, y_m: 0, yaw_deg: 0, length_m: 0.3, width_m: 0.6}\n")
              .string() +
          " --out " + out.string()),
      "landmarks.0: plate lies off the deck");
  EXPECT_FALSE(fs::exists(out / "dataset"));
}

TEST(CliErrors, SetOverridesAreChecked) {
  const fs::path out = testing::TempDir("cli_out_set") / "run";
  ExpectOneLineError(RunCli("run --out " + out.string() + " --set camera.fps=-2"),
                     "--set camera.fps=-2: camera.fps: must be");
  ExpectOneLineError(RunCli("run --out " + out.string() + " --set nonsense.key=1"),
                     "--set nonsense.key=1: unknown key");
  ExpectOneLineError(RunCli("run --out " + out.string() + " --set camera.fps"),
                     "expected key=value");
  EXPECT_FALSE(fs::exists(out / "dataset"));
}

TEST(CliErrors, OneSeedRuleEverywhere) {
  const fs::path out = testing::TempDir("cli_out_seed");
  const std::string scenario = std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml";
  for (const std::string& args : std::vector<std::string>{
           "simulate " + scenario + " --seed -1", "run --seed 9223372036854775808",
           "run --set seed=-1", "run --seed 1e3", "montecarlo --trials 2 --seed -1",
           "ablation --seeds 2 --first-seed -1",
           "ablation --seeds 2 --first-seed 18446744073709551615"}) {
    const Result r = RunCli(args + " --out " + (out / "x").string());
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("seed"), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ":\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(out / "x"));
}

TEST(CliErrors, UnknownCommandsAreNamedWithTheList) {
  const Result r = RunCli("simlate scenarios/straight_line.yaml --out /tmp/x");
  ExpectOneLineError(r, "unknown command 'simlate'");
  for (const char* command : {"simulate", "run", "fuse", "evaluate", "montecarlo", "merge", "gate",
                              "report", "ablation", "keys", "radargram"})
    EXPECT_NE(r.err.find(command), std::string::npos) << command;
  const Result help = RunCli("help");
  EXPECT_EQ(help.code, 0) << help.err;
  EXPECT_EQ(RunCli("").code, 2);  // no command at all
}

TEST(CliErrors, MissingScenarioFileIsNamed) {
  const fs::path out = testing::TempDir("cli_out_missing") / "run";
  ExpectOneLineError(RunCli("simulate /nonexistent/x.yaml --out " + out.string()),
                     "/nonexistent/x.yaml");
}

}  // namespace
}  // namespace trisense::eval
