#include "eval/cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace trisense::eval {

Progress::Progress()
    : tty_(::isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}

void Progress::Update(const std::string& stage, size_t done, size_t total) {
  if (stage != stage_) {
    Finish();
    stage_ = stage;
    last_tenth_ = -1;
    start_ = std::chrono::steady_clock::now();
  }
  const double fraction = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%-10s [%s] %zu/%zu  %.1f s", stage.c_str(), bar.c_str(), done, total,
                 elapsed);
    std::fflush(stderr);
    open_line_ = true;
    if (done >= total) Finish();
    return;
  }
  const int tenth = static_cast<int>(fraction * 10.0);
  if (tenth != last_tenth_) {
    last_tenth_ = tenth;
    std::fprintf(stderr, "%s: %zu/%zu (%d%%) %.1f s\n", stage.c_str(), done, total, tenth * 10,
                 elapsed);
  }
}

void Progress::Finish() {
  if (open_line_) std::fprintf(stderr, "\n");
  open_line_ = false;
}

}  // namespace trisense::eval
