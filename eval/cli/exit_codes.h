#pragma once
// The command line's exit codes (DESIGN.md section 6) and its one-line errors.

#include <cstdio>
#include <string>

namespace trisense::eval {

constexpr int kExitFailed = 1;    // a trial, a study's trial or a gate's bound failed
constexpr int kExitBadInput = 2;  // bad input or configuration

// Prints "trisense: MESSAGE" on stderr and returns `code`.
inline int Fail(const std::string& message, int code) {
  std::fprintf(stderr, "trisense: %s\n", message.c_str());
  return code;
}

}  // namespace trisense::eval
