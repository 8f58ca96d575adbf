#pragma once
// `trisense merge`: the shards of one study (folders written by
// `montecarlo --shard`, on one machine or many) into one study folder, with
// every trial exactly once. Shards of different studies, a trial missing or
// a trial in two shards are refused with a one-line error naming them.

#include <filesystem>
#include <string>
#include <vector>

#include "core/io/status.h"

namespace trisense::eval {

struct MergeOutcome {
  int trials = 0;
  int failed = 0;
};

// Writes out/study.json, out/trials.jsonl (in trial order), out/summary.*,
// and out/trials/NNNNNN as links to the shards' trial folders.
core::Expected<MergeOutcome> MergeStudies(const std::vector<std::filesystem::path>& shards,
                                          const std::filesystem::path& out,
                                          const std::string& command_line);

}  // namespace trisense::eval
