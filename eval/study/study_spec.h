#pragma once
// What a Monte Carlo study is: a scenario, N trials per cell of a sweep grid,
// a base seed, fixed overrides and keys drawn per trial. Trial t of a study
// with N trials per cell is replicate t % N of cell t / N; its seed depends on
// (base seed, replicate) alone, so every cell sees the same seeds (paired
// comparisons) and nothing depends on the thread count or the sharding.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/status.h"
#include "sim/scenario/scenario.h"

namespace trisense::eval {

// `--sweep key=v1,v2,...`: the values (YAML texts) a key takes across cells.
struct Sweep {
  std::string key;
  std::vector<std::string> values;
};
core::Expected<Sweep> ParseSweep(const std::string& argument);

// `--vary key=uniform(a,b) | normal(mean,sd) | choice(v1,v2,...)`: a value
// drawn per trial from the trial's own random stream.
struct Vary {
  enum class Kind { kUniform, kNormal, kChoice };
  std::string key;
  Kind kind = Kind::kUniform;
  double a = 0.0, b = 0.0;           // uniform: [a, b); normal: mean a, sd b
  std::vector<std::string> choices;  // choice: YAML texts
  std::string text;                  // as given, for messages and study.json
};
core::Expected<Vary> ParseVary(const std::string& argument);

// `--shard I/N`: this process runs the trials t with t % N == I.
struct Shard {
  int index = 0;
  int count = 1;
  bool Has(int trial) const { return trial % count == index; }
};
core::Expected<Shard> ParseShard(const std::string& argument);
// The shard of a Slurm array task (SLURM_ARRAY_TASK_ID, _COUNT, _MIN), if the
// environment names one; an error if it names one inconsistently.
core::Expected<Shard> ShardFromSlurmEnvironment(bool* found);

struct StudySpec {
  std::string scenario;  // scenario file; empty: the built-in paper_bridge
  int trials = 1;        // per cell
  std::uint64_t base_seed = 1;
  std::vector<sim::Override> sets;
  std::vector<Sweep> sweeps;
  std::vector<Vary> varies;
  // Seeds base, base + 1, ... instead of hashed from (base, replicate): for
  // studies over named seeds (the ablation's "seeds 1-20").
  bool consecutive_seeds = false;

  int Cells() const;
  int TotalTrials() const { return Cells() * trials; }
  // "key=v, key2=w" for a cell of the grid; "all" without a sweep.
  std::string CellLabel(int cell) const;
};

// Refuses a spec whose scenario, overrides, sweep values or distributions
// cannot make a valid scenario; the error names the argument at fault.
core::Status CheckSpec(const StudySpec& spec);

// Everything that defines the study's results (not where or how fast it
// runs): a study folder is only resumed or merged with an equal identity.
nlohmann::ordered_json StudyIdentity(const StudySpec& spec);

// One trial: its seed and the overrides it applies (sets, then its cell's
// sweep values, then its draws), the seed not among them.
struct TrialPlan {
  int trial = 0;
  int cell = 0;
  int replicate = 0;
  std::uint64_t seed = 0;
  std::vector<sim::Override> overrides;
};
TrialPlan PlanTrial(const StudySpec& spec, int trial);

// Seed of replicate r: a hash of (base, r), below 2^63 like every seed
// (PlanTrial uses base + r instead for consecutive_seeds).
std::uint64_t TrialSeed(std::uint64_t base_seed, int replicate);

}  // namespace trisense::eval
