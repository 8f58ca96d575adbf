#include "eval/study/process_pool.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "core/io/check.h"

namespace trisense::eval {

namespace {

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ProcessPool::~ProcessPool() {
  for (const auto& [pid, child] : running_) ::kill(pid, SIGKILL);
  for (const auto& [pid, child] : running_) ::waitpid(pid, nullptr, 0);
}

core::Status ProcessPool::Start(int id, const std::vector<std::string>& argv,
                                const std::filesystem::path& log,
                                const std::vector<std::string>& env) {
  TS_CHECK(!Full()) << "Start on a full pool";
  TS_CHECK(!argv.empty()) << "Start without a program";
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0)
    return core::Status::Error(log.string() + ": cannot create: " + std::strerror(errno));
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const double start = NowS();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    return core::Status::Error(std::string("cannot start a trial: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(log_fd);
  running_[pid] = {id, start};
  return core::Status::Ok();
}

FinishedProcess ProcessPool::WaitOne() {
  TS_CHECK(!Empty()) << "WaitOne on an empty pool";
  int status = 0;
  rusage usage{};
  pid_t pid = -1;
  do {
    pid = ::wait4(-1, &status, 0, &usage);
  } while (pid < 0 && errno == EINTR);
  TS_CHECK(pid > 0) << "wait4: " << std::strerror(errno);
  const auto it = running_.find(pid);
  TS_CHECK(it != running_.end()) << "wait4 returned a process the pool did not start";
  FinishedProcess f;
  f.id = it->second.id;
  f.wall_s = NowS() - it->second.start_s;
  f.max_rss_mb = usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
  if (WIFEXITED(status)) f.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) f.signal = WTERMSIG(status);
  running_.erase(it);
  return f;
}

}  // namespace trisense::eval
