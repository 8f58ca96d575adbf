#include "eval/study/trial_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/io/file_util.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

json TrialRecord::ToJson() const {
  return {{"trial", trial},         {"seed", seed},     {"cell", cell},
          {"overrides", overrides}, {"status", status}, {"reason", reason},
          {"metrics", metrics},     {"wall_s", wall_s}, {"rss_mb", rss_mb}};
}

Expected<TrialRecord> TrialRecord::FromJson(const json& j) {
  TrialRecord r;
  try {
    r.trial = j.at("trial").get<int>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.cell = j.at("cell").get<int>();
    r.overrides = j.at("overrides");
    r.status = j.at("status").get<std::string>();
    r.reason = j.at("reason").get<std::string>();
    r.metrics = j.at("metrics");
    r.wall_s = j.at("wall_s").get<double>();
    r.rss_mb = j.at("rss_mb").get<double>();
  } catch (const json::exception& e) {
    return Status::Error(std::string("not a trial record: ") + e.what());
  }
  if (r.status != "ok" && r.status != "failed")
    return Status::Error("not a trial record: status '" + r.status + "'");
  return r;
}

Status AppendTrial(const fs::path& path, const TrialRecord& record) {
  const std::string line = record.ToJson().dump() + "\n";
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error(path.string() + ": cannot open: " + std::strerror(errno));
  const ssize_t written = ::write(fd, line.data(), line.size());
  const int write_errno = errno;
  ::fsync(fd);
  ::close(fd);
  if (written != static_cast<ssize_t>(line.size()))
    return Status::Error(path.string() + ": cannot append a trial: " +
                         (written < 0 ? std::strerror(write_errno) : "short write"));
  return Status::Ok();
}

Expected<TrialLog> ReadTrialLog(const fs::path& path) {
  TrialLog log;
  if (!fs::exists(path)) return log;
  Expected<std::string> text = core::ReadTextFile(path);
  if (!text.ok()) return text.status();
  size_t start = 0;
  int line_no = 0;
  while (start < text->size()) {
    const size_t end = text->find('\n', start);
    ++line_no;
    if (end == std::string::npos) {
      log.torn_tail = true;
      break;
    }
    const std::string line = text->substr(start, end - start);
    start = end + 1;
    log.whole_bytes = start;
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception&) {
      return Status::Error(path.string() + ":" + std::to_string(line_no) + ": not JSON");
    }
    Expected<TrialRecord> r = TrialRecord::FromJson(j);
    if (!r.ok())
      return Status::Error(path.string() + ":" + std::to_string(line_no) + ": " +
                           r.status().message());
    log.records.push_back(std::move(*r));
  }
  return log;
}

}  // namespace trisense::eval
