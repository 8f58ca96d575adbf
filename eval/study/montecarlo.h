#pragma once
// `trisense montecarlo`: the trials of a study (study_spec.h) run side by
// side, one process per trial (each single-threaded), into DIR/trials/NNNNNN;
// each finished trial becomes one line of DIR/trials.jsonl; then
// DIR/summary.json and DIR/summary.md. Running the same study again into the
// same DIR runs only the trials that have no line yet (a killed study loses
// at most those in flight); a different study is refused.

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/io/status.h"
#include "eval/study/study_spec.h"

namespace trisense::eval {

struct StudyProgress {
  int done = 0;     // trials with a line in trials.jsonl (this shard)
  int total = 0;    // trials of this shard
  int failed = 0;   // of those done
  int resumed = 0;  // done before this run started
  double elapsed_s = 0.0;
};

struct MonteCarloOptions {
  StudySpec spec;
  std::filesystem::path out;
  int threads = 0;  // trials at once; 0: one per core
  Shard shard;
  bool keep_images = false;             // keep each trial's images, frame overlays and curtain PLY
  std::string trial_executable;         // the trisense binary; each trial is its `run`
  std::vector<std::string> trial_args;  // after each trial's `run SCENARIO --out DIR`
  std::string command_line;             // recorded in study.json
  std::function<void(const StudyProgress&)> progress;
  std::function<void(const std::string&)> warn;
};

struct StudyOutcome {
  int total = 0;    // trials of this shard
  int resumed = 0;  // found finished in trials.jsonl
  int ran = 0;      // run now
  int failed = 0;   // of all `total`
};

// Bad input (the spec, a DIR holding another study) is an error; failed
// trials are results, counted in the outcome.
core::Expected<StudyOutcome> RunMonteCarlo(const MonteCarloOptions& options);

// study.json of a study folder (written by montecarlo or merge).
core::Expected<nlohmann::ordered_json> ReadStudyJson(const std::filesystem::path& dir);
// The folder of trial t inside a study folder.
std::filesystem::path TrialDir(const std::filesystem::path& study_dir, int trial);

}  // namespace trisense::eval
