#include "eval/cli/study_commands.h"
#include "eval/json_file/json_file.h"

#include "eval/cli/exit_codes.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/io/file_util.h"
#include "eval/report/report.h"
#include "eval/study/ablation.h"
#include "eval/study/gate.h"
#include "eval/study/merge.h"
#include "eval/study/montecarlo.h"
#include "eval/study/summary.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

std::string Duration(double s) {
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof(buf), "%.0f s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%dh%02dm", static_cast<int>(s) / 3600,
                  (static_cast<int>(s) / 60) % 60);
  }
  return buf;
}

// "montecarlo: 12/100 trials, 1 failed, 3m12s, ETA 20m05s": redrawn in place
// on a terminal; otherwise a line per tenth of the study or per half minute.
class StudyProgressLine {
 public:
  StudyProgressLine() : tty_(::isatty(STDERR_FILENO) != 0) {}
  ~StudyProgressLine() {
    if (open_) std::fprintf(stderr, "\n");
  }
  void Update(const StudyProgress& p) {
    const int ran = p.done - p.resumed;
    const std::string eta = ran > 0 && p.done < p.total
                                ? ", ETA " + Duration(p.elapsed_s / ran * (p.total - p.done))
                                : "";
    char line[256];
    std::snprintf(line, sizeof(line), "montecarlo: %d/%d trials, %d failed, %s%s%s", p.done,
                  p.total, p.failed, Duration(p.elapsed_s).c_str(), eta.c_str(),
                  p.resumed ? (" (" + std::to_string(p.resumed) + " resumed)").c_str() : "");
    if (tty_) {
      std::fprintf(stderr, "\r%-78s", line);
      open_ = true;
      return;
    }
    const int tenth = p.total ? 10 * p.done / p.total : 10;
    if (tenth != last_tenth_ || p.elapsed_s - last_print_s_ >= 30.0 || p.done == p.total) {
      if (p.done == last_done_ && last_tenth_ >= 0) return;
      std::fprintf(stderr, "%s\n", line);
      last_tenth_ = tenth;
      last_done_ = p.done;
      last_print_s_ = p.elapsed_s;
    }
  }

 private:
  bool tty_;
  bool open_ = false;
  int last_tenth_ = -1;
  int last_done_ = -1;
  double last_print_s_ = 0.0;
};

// The options of a study from its arguments; 0, or the exit code after
// printing the error.
int StudyOptions(const MonteCarloArgs& a, MonteCarloOptions& o) {
  o.spec.scenario = a.scenario;
  o.spec.trials = a.trials;
  const core::Expected<std::uint64_t> seed = sim::ParseSeed(a.seed, "--seed");
  if (!seed.ok()) return Fail(seed.status().message(), kExitBadInput);
  o.spec.base_seed = *seed;
  for (const std::string& s : a.sets) {
    const core::Expected<sim::Override> ov = sim::ParseOverride(s);
    if (!ov.ok()) return Fail(ov.status().message(), kExitBadInput);
    if (ov->key == "seed")
      return Fail("--set seed: a study's seeds come from --seed", kExitBadInput);
    o.spec.sets.push_back(*ov);
  }
  for (const std::string& s : a.sweeps) {
    const core::Expected<Sweep> sw = ParseSweep(s);
    if (!sw.ok()) return Fail(sw.status().message(), kExitBadInput);
    o.spec.sweeps.push_back(*sw);
  }
  for (const std::string& s : a.varies) {
    const core::Expected<Vary> v = ParseVary(s);
    if (!v.ok()) return Fail(v.status().message(), kExitBadInput);
    o.spec.varies.push_back(*v);
  }
  if (a.threads < 0) return Fail("--threads must be >= 0", kExitBadInput);
  if (!a.shard.empty()) {
    const core::Expected<Shard> shard = ParseShard(a.shard);
    if (!shard.ok()) return Fail(shard.status().message(), kExitBadInput);
    o.shard = *shard;
  } else {
    bool found = false;
    const core::Expected<Shard> shard = ShardFromSlurmEnvironment(&found);
    if (!shard.ok()) return Fail(shard.status().message(), kExitBadInput);
    o.shard = *shard;
  }
  std::error_code ec;
  o.trial_executable = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) return Fail("cannot find the trisense executable: " + ec.message(), kExitBadInput);
  o.out = a.out;
  o.threads = a.threads;
  o.keep_images = a.keep_images;
  o.command_line = a.command_line;
  o.warn = [](const std::string& w) { std::fprintf(stderr, "trisense: warning: %s\n", w.c_str()); };
  return 0;
}

// The study's closing line on stderr, and its exit code: 1 when a trial
// failed, unless --allow-failures.
int StudyExit(const char* command, const StudyOutcome& s, const MonteCarloArgs& a) {
  std::fprintf(stderr, "%s: %d trials (%d run now, %d resumed), %d failed -> %s\n", command,
               s.total, s.ran, s.resumed, s.failed, a.out.c_str());
  return s.failed > 0 && !a.allow_failures ? kExitFailed : 0;
}

}  // namespace

int RunMonteCarloCommand(const MonteCarloArgs& a) {
  MonteCarloOptions o;
  if (const int code = StudyOptions(a, o)) return code;
  StudyProgressLine progress;
  o.progress = [&](const StudyProgress& p) { progress.Update(p); };
  const core::Expected<StudyOutcome> outcome = RunMonteCarlo(o);
  if (!outcome.ok()) return Fail(outcome.status().message(), kExitBadInput);
  const core::Expected<std::string> md = core::ReadTextFile(fs::path(a.out) / "summary.md");
  if (md.ok()) std::printf("%s", md->c_str());
  return StudyExit("montecarlo", *outcome, a);
}

int RunAblationCommand(const MonteCarloArgs& a) {
  if (a.trials < 1) return Fail("--seeds must be at least 1", kExitBadInput);
  MonteCarloOptions o;
  if (const int code = StudyOptions(a, o)) return code;
  StudyProgressLine progress;
  o.progress = [&](const StudyProgress& p) { progress.Update(p); };
  const core::Expected<AblationOutcome> outcome = RunAblation(o);
  if (!outcome.ok()) return Fail(outcome.status().message(), kExitBadInput);
  std::printf("%s", outcome->table.c_str());
  return StudyExit("ablation", outcome->study, a);
}

int RunMergeCommand(const std::vector<std::string>& dirs, const std::string& out,
                    const std::string& command_line) {
  std::vector<fs::path> paths(dirs.begin(), dirs.end());
  const core::Expected<MergeOutcome> m = MergeStudies(paths, out, command_line);
  if (!m.ok()) return Fail(m.status().message(), kExitBadInput);
  std::fprintf(stderr, "merged %zu folders: %d trials, %d failed -> %s\n", dirs.size(), m->trials,
               m->failed, out.c_str());
  return 0;
}

int RunGateCommand(const GateArgs& a) {
  const fs::path dir = a.dir;
  const core::Expected<json> study = ReadStudyJson(dir);
  if (!study.ok()) return Fail(study.status().message(), kExitBadInput);
  const core::Expected<json> summary_read = ReadJsonFile(dir / "summary.json");
  if (!summary_read.ok()) return Fail(summary_read.status().message(), kExitBadInput);
  const json& summary = *summary_read;
  std::vector<GateBound> bounds = StudyGateBounds(*study);
  for (const auto& [list, is_max] : {std::pair{&a.max, true}, std::pair{&a.min, false}}) {
    for (const std::string& s : *list) {
      const core::Expected<GateBound> b = ParseGateBound(s, is_max);
      if (!b.ok()) return Fail(b.status().message(), kExitBadInput);
      bounds.push_back(*b);
    }
  }
  if (bounds.empty())
    return Fail(dir.string() + ": no bounds (give --max/--min or a gates: block in the scenario)",
                kExitBadInput);
  const core::Expected<std::vector<GateCase>> cases = EvaluateGate(summary, bounds);
  if (!cases.ok()) return Fail(cases.status().message(), kExitBadInput);
  const core::Status xml = core::WriteTextFile(dir / "gate-junit.xml", GateJunitXml(*cases));
  if (!xml.ok()) return Fail(xml.message(), kExitBadInput);
  const std::string md = GateMarkdown(*cases);
  const core::Status md_written = core::WriteTextFile(dir / "gate.md", md);
  if (!md_written.ok()) return Fail(md_written.message(), kExitBadInput);
  std::printf("%s", md.c_str());
  int failures = 0;
  for (const GateCase& c : *cases) failures += !c.passed;
  return failures ? kExitFailed : 0;
}

int RunReportCommand(const std::string& dir) {
  const core::Expected<fs::path> index = WriteReport(dir);
  if (!index.ok()) return Fail(index.status().message(), kExitBadInput);
  std::fprintf(stderr, "report -> %s\n", index->string().c_str());
  return 0;
}

}  // namespace trisense::eval
