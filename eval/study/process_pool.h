#pragma once
// Child processes run side by side, at most `capacity` at once, each with
// its output in a log file. A study runs each trial in its own process: a
// crash or an abort in one trial is that trial's failure, not the study's,
// and the kernel measures each trial's peak memory. Children die with the
// parent (PR_SET_PDEATHSIG), so a killed study leaves no trial running.

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/io/status.h"

namespace trisense::eval {

struct FinishedProcess {
  int id = 0;          // the caller's id given to Start
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
  double wall_s = 0.0;
  double max_rss_mb = 0.0;  // peak resident set
};

class ProcessPool {
 public:
  explicit ProcessPool(int capacity) : capacity_(capacity) {}
  ~ProcessPool();  // kills and reaps what is still running

  bool Full() const { return static_cast<int>(running_.size()) >= capacity_; }
  bool Empty() const { return running_.empty(); }
  // Starts argv[0] with `argv`, stdout and stderr to `log`, and the extra
  // environment `env` ("NAME=value").
  core::Status Start(int id, const std::vector<std::string>& argv, const std::filesystem::path& log,
                     const std::vector<std::string>& env);
  // Waits for any child to end.
  FinishedProcess WaitOne();

 private:
  struct Child {
    int id;
    double start_s;
  };
  int capacity_;
  std::map<pid_t, Child> running_;
};

}  // namespace trisense::eval
