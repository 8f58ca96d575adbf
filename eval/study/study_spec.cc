#include "eval/study/study_spec.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/io/csv.h"
#include "eval/fusion_keys/fusion_keys.h"
#include "sim/random/rng.h"

namespace trisense::eval {

using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

constexpr std::uint64_t kSeedLimit = 1ULL << 63;
constexpr std::uint64_t kTrialSeedTag = 0x7472696173656564ULL;  // "triaseed"

std::vector<std::string> SplitTopLevel(const std::string& text) {
  std::vector<std::string> parts;
  std::string cur;
  int depth = 0;
  for (char c : text) {
    if (c == '[' || c == '{' || c == '(') ++depth;
    if (c == ']' || c == '}' || c == ')') --depth;
    if (c == ',' && depth == 0) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  for (std::string& p : parts) {
    const size_t b = p.find_first_not_of(" \t");
    const size_t e = p.find_last_not_of(" \t");
    p = b == std::string::npos ? "" : p.substr(b, e - b + 1);
  }
  return parts;
}

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(*out);
}

// FNV-1a: a stable 64-bit id for a key's name.
std::uint64_t NameHash(const std::string& name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

std::string Draw(const Vary& v, std::uint64_t base_seed, int replicate) {
  sim::Rng rng(sim::HashKey(base_seed, NameHash(v.key)), static_cast<std::uint64_t>(replicate),
               sim::Stream::kStudyVary);
  switch (v.kind) {
    case Vary::Kind::kUniform:
      return core::FormatDouble(rng.Uniform(v.a, v.b));
    case Vary::Kind::kNormal:
      return core::FormatDouble(rng.Normal(v.a, v.b));
    case Vary::Kind::kChoice:
      return v.choices[std::min(v.choices.size() - 1,
                                static_cast<size_t>(rng.Uniform() * v.choices.size()))];
  }
  return "";
}

// The values of every sweep at `cell` (first sweep slowest).
std::vector<sim::Override> CellOverrides(const StudySpec& spec, int cell) {
  std::vector<sim::Override> out(spec.sweeps.size());
  for (size_t i = spec.sweeps.size(); i-- > 0;) {
    const Sweep& s = spec.sweeps[i];
    const int n = static_cast<int>(s.values.size());
    out[i] = {s.key, s.values[cell % n]};
    cell /= n;
  }
  return out;
}

Status CheckScenario(const StudySpec& spec, std::vector<sim::Override> overrides,
                     const std::string& argument) {
  const Expected<sim::Scenario> s = LoadFusionScenario(spec.scenario, overrides);
  if (s.ok()) return Status::Ok();
  return Status::Error(argument.empty() ? s.status().message()
                                        : argument + ": " + s.status().message());
}

}  // namespace

Expected<Sweep> ParseSweep(const std::string& argument) {
  const size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == argument.size())
    return Status::Error("--sweep " + argument + ": expected key=v1,v2,...");
  Sweep s{argument.substr(0, eq), SplitTopLevel(argument.substr(eq + 1))};
  for (const std::string& v : s.values) {
    if (v.empty()) return Status::Error("--sweep " + argument + ": an empty value");
  }
  return s;
}

Expected<Vary> ParseVary(const std::string& argument) {
  const auto bad = [&](const std::string& why) {
    return Status::Error("--vary " + argument + ": " + why);
  };
  const size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0)
    return bad("expected key=uniform(a,b), key=normal(mean,sd) or key=choice(v1,v2,...)");
  Vary v;
  v.key = argument.substr(0, eq);
  v.text = argument.substr(eq + 1);
  const size_t open = v.text.find('(');
  if (open == std::string::npos || v.text.back() != ')')
    return bad("expected uniform(a,b), normal(mean,sd) or choice(v1,v2,...)");
  const std::string name = v.text.substr(0, open);
  const std::vector<std::string> args =
      SplitTopLevel(v.text.substr(open + 1, v.text.size() - open - 2));
  if (name == "choice") {
    v.kind = Vary::Kind::kChoice;
    for (const std::string& a : args) {
      if (a.empty()) return bad("an empty choice");
    }
    v.choices = args;
    return v;
  }
  if (name != "uniform" && name != "normal")
    return bad("unknown distribution '" + name + "' (uniform, normal or choice)");
  if (args.size() != 2 || !ParseNumber(args[0], &v.a) || !ParseNumber(args[1], &v.b))
    return bad(name + " takes two finite numbers");
  if (name == "uniform") {
    if (!(v.a < v.b)) return bad("uniform(a,b) needs a < b");
    v.kind = Vary::Kind::kUniform;
  } else {
    if (!(v.b > 0.0)) return bad("normal(mean,sd) needs sd > 0");
    v.kind = Vary::Kind::kNormal;
  }
  return v;
}

Expected<Shard> ParseShard(const std::string& argument) {
  const size_t slash = argument.find('/');
  const auto bad = [&] {
    return Status::Error("--shard " + argument + ": expected I/N with 0 <= I < N");
  };
  if (slash == std::string::npos) return bad();
  double i = 0, n = 0;
  if (!ParseNumber(argument.substr(0, slash), &i) || !ParseNumber(argument.substr(slash + 1), &n))
    return bad();
  if (i != std::floor(i) || n != std::floor(n) || n < 1 || i < 0 || i >= n || n > 1e6) return bad();
  return Shard{static_cast<int>(i), static_cast<int>(n)};
}

Expected<Shard> ShardFromSlurmEnvironment(bool* found) {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  *found = id != nullptr;
  if (id == nullptr) return Shard{};
  double i = 0, n = 0, m = 0;
  if (count == nullptr || !ParseNumber(id, &i) || !ParseNumber(count, &n) ||
      (min != nullptr && !ParseNumber(min, &m))) {
    return Status::Error(
        "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT (and _MIN) do not make a shard");
  }
  const std::string text = std::to_string(static_cast<long long>(i - m)) + "/" +
                           std::to_string(static_cast<long long>(n));
  Expected<Shard> shard = ParseShard(text);
  if (!shard.ok())
    return Status::Error("Slurm array task " + std::string(id) + " of " + count + " (min " +
                         (min ? min : "0") + ") is not a shard I/N: " + text +
                         " (use a contiguous --array)");
  return shard;
}

int StudySpec::Cells() const {
  int cells = 1;
  for (const Sweep& s : sweeps) cells *= static_cast<int>(s.values.size());
  return cells;
}

std::string StudySpec::CellLabel(int cell) const {
  if (sweeps.empty()) return "all";
  std::string label;
  for (const sim::Override& o : CellOverrides(*this, cell))
    label += (label.empty() ? "" : ", ") + o.key + "=" + o.value;
  return label;
}

Status CheckSpec(const StudySpec& spec) {
  if (spec.trials < 1) return Status::Error("--trials must be at least 1");
  if (spec.base_seed >= kSeedLimit ||
      (spec.consecutive_seeds && spec.base_seed + spec.trials > kSeedLimit))
    return Status::Error("the study's seeds must be below 2^63");
  TS_RETURN_IF_ERROR(CheckScenario(spec, spec.sets, ""));
  if (static_cast<double>(spec.Cells()) * spec.trials > 1e7)
    return Status::Error("the study has more than 10^7 trials");
  for (const Sweep& s : spec.sweeps) {
    if (s.key == "seed") return Status::Error("--sweep seed: the seeds come from --seed");
    for (const std::string& v : s.values) {
      std::vector<sim::Override> o = spec.sets;
      o.push_back({s.key, v});
      TS_RETURN_IF_ERROR(CheckScenario(spec, o, "--sweep " + s.key + "=" + v));
    }
  }
  for (const Vary& v : spec.varies) {
    if (v.key == "seed") return Status::Error("--vary seed: the seeds come from --seed");
    std::vector<std::string> probes = v.choices;
    if (v.kind == Vary::Kind::kUniform) probes = {core::FormatDouble(v.a), core::FormatDouble(v.b)};
    if (v.kind == Vary::Kind::kNormal) probes = {core::FormatDouble(v.a)};
    for (const std::string& p : probes) {
      std::vector<sim::Override> o = spec.sets;
      o.push_back({v.key, p});
      TS_RETURN_IF_ERROR(CheckScenario(spec, o, "--vary " + v.key + "=" + v.text));
    }
  }
  return Status::Ok();
}

json StudyIdentity(const StudySpec& spec) {
  std::vector<sim::Override> none;
  // The gates judge results; they do not make them, so they are not part of the identity.
  Expected<sim::Scenario> scenario = LoadFusionScenario(spec.scenario, none);
  if (scenario.ok()) scenario->gates.clear();
  json sets = json::array(), sweeps = json::array(), varies = json::array();
  for (const sim::Override& o : spec.sets) sets.push_back(o.key + "=" + o.value);
  for (const Sweep& s : spec.sweeps) sweeps.push_back({{"key", s.key}, {"values", s.values}});
  for (const Vary& v : spec.varies) varies.push_back({{"key", v.key}, {"distribution", v.text}});
  return {{"scenario", scenario.ok() ? sim::FormatScenario(*scenario) : std::string()},
          {"trials_per_cell", spec.trials},
          {"base_seed", spec.base_seed},
          {"seeds", spec.consecutive_seeds ? "consecutive" : "hashed"},
          {"set", sets},
          {"sweep", sweeps},
          {"vary", varies}};
}

TrialPlan PlanTrial(const StudySpec& spec, int trial) {
  TrialPlan p;
  p.trial = trial;
  p.cell = trial / spec.trials;
  p.replicate = trial % spec.trials;
  p.seed = spec.consecutive_seeds ? spec.base_seed + static_cast<std::uint64_t>(p.replicate)
                                  : TrialSeed(spec.base_seed, p.replicate);
  p.overrides = spec.sets;
  for (const sim::Override& o : CellOverrides(spec, p.cell)) p.overrides.push_back(o);
  for (const Vary& v : spec.varies)
    p.overrides.push_back({v.key, Draw(v, spec.base_seed, p.replicate)});
  return p;
}

std::uint64_t TrialSeed(std::uint64_t base_seed, int replicate) {
  return sim::HashKey(base_seed, static_cast<std::uint64_t>(replicate), kTrialSeedTag) &
         (kSeedLimit - 1);
}

}  // namespace trisense::eval
