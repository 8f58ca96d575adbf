#pragma once
// Helpers shared by the tests: private temporary folders that are removed
// when the test program ends.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace trisense::testing {

// A fresh folder /tmp/trisense_test_<pid>/<name>, removed at exit.
inline std::filesystem::path TempDir(const std::string& name) {
  static std::once_flag once;
  static std::filesystem::path root;
  std::call_once(once, [] {
    root = std::filesystem::temp_directory_path() / ("trisense_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(root);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(root, ec);
    });
  });
  const std::filesystem::path dir = root / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace trisense::testing
