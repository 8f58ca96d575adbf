#pragma once
// A study folder's trials as comparable records: trial -> its line of
// trials.jsonl without what measures the machine rather than the method
// (wall times, peak memory).

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "eval/study/trial_log.h"

namespace trisense::eval {

inline std::map<int, nlohmann::ordered_json> StudyResults(const std::filesystem::path& dir) {
  std::map<int, nlohmann::ordered_json> out;
  const TrialLog log = ReadTrialLog(dir / "trials.jsonl").value();
  for (const TrialRecord& r : log.records) {
    nlohmann::ordered_json j = r.ToJson();
    j.erase("wall_s");
    j.erase("rss_mb");
    j["metrics"].erase("stage_wall_s");
    j["metrics"].erase("fusion_wall_s");
    EXPECT_FALSE(out.count(r.trial)) << "trial " << r.trial << " twice in " << dir;
    out[r.trial] = j;
  }
  return out;
}

}  // namespace trisense::eval
