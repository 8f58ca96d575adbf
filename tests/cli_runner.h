#pragma once
// Running the trisense executable from a test, as a user or a script would:
// its exit code and what it printed.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/io/file_util.h"
#include "tests/test_util.h"

namespace trisense::testing {

struct CliResult {
  int code = -1;
  std::string out, err;
};

// `trisense ARGS` with stdout and stderr captured; `env` is prefixed to the
// command line ("NAME=value ...").
inline CliResult RunCli(const std::string& args, const std::string& env = "") {
  static int calls = 0;
  const std::filesystem::path dir = TempDir("cli_io_" + std::to_string(calls++));
  const std::string cmd = env + (env.empty() ? "" : " ") + std::string(TRISENSE_CLI) + " " + args +
                          " >" + (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
          core::ReadTextFile(dir / "out").value(), core::ReadTextFile(dir / "err").value()};
}

inline nlohmann::ordered_json ReadJsonFile(const std::filesystem::path& path) {
  return nlohmann::ordered_json::parse(core::ReadTextFile(path).value());
}

// `j` with every wall-clock figure taken out: the values of the keys that end
// in "wall_s" (a number, or an object of them), the one part of the results
// that differs between two runs of a seed.
template <typename Json>
Json WithoutWallTimes(Json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& key = it.key();
      if (key.size() >= 6 && key.compare(key.size() - 6, 6, "wall_s") == 0) {
        it = j.erase(it);
      } else {
        *it = WithoutWallTimes(std::move(*it));
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& value : j) value = WithoutWallTimes(std::move(value));
  }
  return j;
}

}  // namespace trisense::testing
