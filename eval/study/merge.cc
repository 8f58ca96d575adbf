#include "eval/study/merge.h"

#include <map>

#include <nlohmann/json.hpp>

#include "core/io/file_util.h"
#include "eval/study/montecarlo.h"
#include "eval/study/summary.h"
#include "eval/study/trial_log.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

// "3, 5, 9" (the first ten, then how many more).
std::string ListTrials(const std::vector<int>& trials) {
  std::string s;
  for (size_t i = 0; i < trials.size() && i < 10; ++i)
    s += (i ? ", " : "") + std::to_string(trials[i]);
  if (trials.size() > 10) s += " and " + std::to_string(trials.size() - 10) + " more";
  return s;
}

}  // namespace

Expected<MergeOutcome> MergeStudies(const std::vector<fs::path>& shards, const fs::path& out,
                                    const std::string& command_line) {
  if (shards.empty()) return Status::Error("merge: no study folders given");
  std::error_code ec;
  for (const fs::path& s : shards) {
    if (fs::exists(out) && fs::equivalent(s, out, ec))
      return Status::Error("merge: --out " + out.string() + " is one of the inputs");
  }
  json first;
  std::map<int, std::pair<TrialRecord, fs::path>> by_trial;
  std::vector<int> doubled;
  json sources = json::array();
  for (const fs::path& dir : shards) {
    Expected<json> study = ReadStudyJson(dir);
    if (!study.ok()) return study.status();
    if (first.is_null()) {
      first = *study;
    } else if ((*study)["identity"] != first["identity"]) {
      return Status::Error("merge: " + dir.string() + " is not a shard of the same study as " +
                           shards.front().string());
    }
    Expected<TrialLog> log = ReadTrialLog(dir / "trials.jsonl");
    if (!log.ok()) return log.status();
    if (log->torn_tail)
      return Status::Error("merge: " + (dir / "trials.jsonl").string() +
                           " ends in a torn line; run its study again to finish it");
    for (TrialRecord& r : log->records) {
      if (by_trial.count(r.trial)) {
        doubled.push_back(r.trial);
        continue;
      }
      by_trial.emplace(r.trial, std::make_pair(std::move(r), fs::absolute(dir)));
    }
    sources.push_back(fs::absolute(dir).string());
  }
  if (!doubled.empty())
    return Status::Error("merge: trials in more than one folder: " + ListTrials(doubled));
  const int total = first["trials_total"].get<int>();
  std::vector<int> missing, outside;
  for (int t = 0; t < total; ++t) {
    if (!by_trial.count(t)) missing.push_back(t);
  }
  for (const auto& [t, unused] : by_trial) {
    if (t < 0 || t >= total) outside.push_back(t);
  }
  if (!outside.empty())
    return Status::Error("merge: trials outside the study's 0.." + std::to_string(total - 1) +
                         ": " + ListTrials(outside));
  if (!missing.empty())
    return Status::Error("merge: " + std::to_string(missing.size()) + " of " +
                         std::to_string(total) + " trials missing: " + ListTrials(missing));

  fs::create_directories(out / "trials", ec);
  if (ec) return Status::Error(out.string() + ": cannot create folder: " + ec.message());
  json study = first;
  study["command"] = command_line;
  study["shard"] = {{"index", 0}, {"count", 1}};
  study["merged_from"] = sources;
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "study.json", study.dump(2) + "\n"));
  std::string lines;
  std::vector<TrialRecord> records;
  MergeOutcome outcome;
  for (auto& [t, entry] : by_trial) {
    lines += entry.first.ToJson().dump() + "\n";
    outcome.failed += entry.first.status != "ok";
    const fs::path link = TrialDir(out, t);
    const fs::path target = TrialDir(entry.second, t);
    fs::remove(link, ec);
    if (fs::exists(target)) fs::create_directory_symlink(target, link, ec);
    records.push_back(entry.first);
  }
  outcome.trials = static_cast<int>(records.size());
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "trials.jsonl", lines));
  std::vector<std::string> labels = first["cells"].get<std::vector<std::string>>();
  const json summary = BuildSummary(records, labels, total);
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "summary.json", summary.dump(2) + "\n"));
  TS_RETURN_IF_ERROR(core::WriteTextFile(out / "summary.md", SummaryMarkdown(summary)));
  return outcome;
}

}  // namespace trisense::eval
