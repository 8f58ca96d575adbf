#pragma once
// What the benchmark executables share: a wall clock, and a scratch folder
// for the process, removed at exit.

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

namespace trisense::bench {

inline double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

inline const std::filesystem::path& Scratch() {
  static const struct Dir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("trisense_bench_" + std::to_string(getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  } dir;
  return dir.path;
}

}  // namespace trisense::bench
