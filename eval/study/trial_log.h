#pragma once
// trials.jsonl: one JSON line per finished trial (DESIGN.md section 3),
// appended with one write(2) on an O_APPEND descriptor, so a killed study
// leaves whole lines; a torn last line (a full disk, a copy cut short) is
// reported and dropped on reading, never parsed into a result.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/status.h"

namespace trisense::eval {

struct TrialRecord {
  int trial = 0;
  std::uint64_t seed = 0;
  int cell = 0;
  nlohmann::ordered_json overrides = nlohmann::ordered_json::object();  // key -> value applied
  std::string status;                                                   // "ok" or "failed"
  std::string reason;  // why it failed; empty when ok
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();  // metrics.json, if any
  double wall_s = 0.0;
  double rss_mb = 0.0;  // peak resident set of the trial's process

  nlohmann::ordered_json ToJson() const;
  static core::Expected<TrialRecord> FromJson(const nlohmann::ordered_json& j);
};

// Appends one record as one line.
core::Status AppendTrial(const std::filesystem::path& path, const TrialRecord& record);

struct TrialLog {
  std::vector<TrialRecord> records;  // in file order
  bool torn_tail = false;            // the last line had no newline and was dropped
  size_t whole_bytes = 0;            // bytes up to the end of the last whole line
};
// Reads trials.jsonl; a missing file is an empty log. A malformed whole line
// is an error naming the file and line.
core::Expected<TrialLog> ReadTrialLog(const std::filesystem::path& path);

}  // namespace trisense::eval
