#pragma once
// Progress on stderr: a bar redrawn in place on a terminal, plain lines at
// every tenth otherwise (logs, CI). Results never go only here.

#include <chrono>
#include <cstddef>
#include <string>

namespace trisense::eval {

class Progress {
 public:
  Progress();
  // Reports `done` of `total` units of `stage`.
  void Update(const std::string& stage, size_t done, size_t total);
  // Ends the current bar's line, if any.
  void Finish();

 private:
  bool tty_;
  std::string stage_;
  int last_tenth_ = -1;
  bool open_line_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace trisense::eval
