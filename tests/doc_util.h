#pragma once
// Docs that show a shipped script verbatim: every non-empty line of the
// script must stand as a line of the page.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/file_util.h"

namespace trisense::testing {

inline void ExpectDocShowsScript(const std::filesystem::path& doc,
                                 const std::filesystem::path& script) {
  const std::string text = core::ReadTextFile(doc).value();
  std::ifstream in(script);
  int lines = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    ++lines;
    EXPECT_NE(text.find(line + "\n"), std::string::npos) << doc << " lacks: " << line;
  }
  EXPECT_GT(lines, 10) << script;
}

}  // namespace trisense::testing
