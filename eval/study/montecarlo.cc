#include "eval/study/montecarlo.h"

#include <sys/file.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "core/io/file_util.h"
#include "eval/fusion_keys/fusion_keys.h"
#include "eval/study/process_pool.h"
#include "eval/study/summary.h"
#include "eval/study/trial_log.h"
#include "trisense_version.h"

namespace trisense::eval {

namespace fs = std::filesystem;
using core::Expected;
using core::Status;
using json = nlohmann::ordered_json;

namespace {

// An exclusive lock on DIR/.lock for the study's lifetime: two studies
// appending to one trials.jsonl would corrupt each other's resume.
class DirLock {
 public:
  static Expected<DirLock> Acquire(const fs::path& dir) {
    const fs::path path = dir / ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return Status::Error(path.string() + ": cannot open: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return Status::Error(dir.string() + ": another trisense study is running in this folder");
    }
    return DirLock(fd);
  }
  DirLock(DirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  DirLock& operator=(DirLock&&) = delete;
  ~DirLock() {
    if (fd_ >= 0) ::close(fd_);
  }

 private:
  explicit DirLock(int fd) : fd_(fd) {}
  int fd_;
};

json Machine() {
  utsname u{};
  ::uname(&u);
  return {{"hostname", u.nodename},
          {"system", std::string(u.sysname) + " " + u.release + " " + u.machine},
          {"cores", std::thread::hardware_concurrency()}};
}

std::string LastLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

// The record of a finished trial process: metrics.json decides when the
// trial got that far; otherwise how the process ended.
TrialRecord Record(const TrialPlan& plan, const FinishedProcess& f, const fs::path& dir) {
  TrialRecord r;
  r.trial = plan.trial;
  r.seed = plan.seed;
  r.cell = plan.cell;
  for (const sim::Override& o : plan.overrides) r.overrides[o.key] = o.value;
  r.wall_s = f.wall_s;
  r.rss_mb = f.max_rss_mb;
  const fs::path metrics_path = dir / "metrics.json";
  if (f.signal == 0 && (f.exit_code == 0 || f.exit_code == 1) && fs::exists(metrics_path)) {
    const Expected<std::string> text = core::ReadTextFile(metrics_path);
    try {
      r.metrics = json::parse(text.ok() ? *text : std::string());
      r.status = r.metrics.value("status", std::string("failed"));
      r.reason = r.metrics.value("reason", std::string());
      if (r.status != "ok" && r.reason.empty()) r.reason = "failed without a reason";
      if (r.status != "ok") r.status = "failed";
      return r;
    } catch (const json::exception&) {
      r.metrics = json::object();
    }
  }
  r.status = "failed";
  const std::string last = LastLine(dir / "trial.log");
  if (f.signal != 0) {
    r.reason = "crashed: signal " + std::to_string(f.signal) + " (" + strsignal(f.signal) + ")";
  } else {
    r.reason = "exit code " + std::to_string(f.exit_code) + (last.empty() ? "" : ": " + last);
  }
  return r;
}

TrialRecord BadScenario(const TrialPlan& plan, const std::string& why) {
  TrialRecord r;
  r.trial = plan.trial;
  r.seed = plan.seed;
  r.cell = plan.cell;
  for (const sim::Override& o : plan.overrides) r.overrides[o.key] = o.value;
  r.status = "failed";
  r.reason = "scenario: " + why;
  return r;
}

Status WriteStudyJson(const MonteCarloOptions& o, const json& identity) {
  json cells = json::array();
  for (int c = 0; c < o.spec.Cells(); ++c) cells.push_back(o.spec.CellLabel(c));
  json gates = json::array();
  const Expected<sim::Scenario> scenario = LoadFusionScenario(o.spec.scenario, o.spec.sets);
  for (const sim::GateSpec& g : scenario.ok() ? scenario->gates : std::vector<sim::GateSpec>{}) {
    json bound = {{"metric", g.metric}};
    if (g.min) bound["min"] = *g.min;
    if (g.max) bound["max"] = *g.max;
    gates.push_back(bound);
  }
  const json study = {{"identity", identity},
                      {"command", o.command_line},
                      {"version", TRISENSE_VERSION},
                      {"machine", Machine()},
                      {"shard", {{"index", o.shard.index}, {"count", o.shard.count}}},
                      {"trials_total", o.spec.TotalTrials()},
                      {"cells", cells},
                      {"gates", gates}};
  return core::WriteTextFile(o.out / "study.json", study.dump(2) + "\n");
}

// Study folder checks: the same study (identity and shard) or a new folder.
Status CheckResumable(const MonteCarloOptions& o, const json& identity) {
  if (!fs::exists(o.out / "study.json")) {
    if (fs::exists(o.out / "trials.jsonl"))
      return Status::Error((o.out / "trials.jsonl").string() +
                           ": trials without a study.json; use another --out");
    return Status::Ok();
  }
  Expected<json> old = ReadStudyJson(o.out);
  if (!old.ok()) return old.status();
  if ((*old)["identity"] != identity) {
    std::string what = "scenario, trials, seed or overrides";
    for (const auto& [key, value] : identity.items()) {
      if ((*old)["identity"].value(key, json()) != value) {
        what = key;
        break;
      }
    }
    return Status::Error(o.out.string() + " holds another study (its " + what +
                         " differs); use another --out");
  }
  const json shard = {{"index", o.shard.index}, {"count", o.shard.count}};
  if ((*old)["shard"] != shard)
    return Status::Error(o.out.string() + " holds shard " +
                         std::to_string((*old)["shard"]["index"].get<int>()) + "/" +
                         std::to_string((*old)["shard"]["count"].get<int>()) +
                         " of this study; use another --out");
  return Status::Ok();
}

// Every sweep key is a fusion key: the cells differ only in how the same
// surveys are fused (draws of --vary depend on the replicate alone).
bool SweepsFusionKeysOnly(const StudySpec& spec) {
  if (spec.sweeps.empty()) return false;
  for (const Sweep& sweep : spec.sweeps) {
    if (sweep.key.rfind("fusion.", 0) != 0) return false;
  }
  return true;
}

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

fs::path TrialDir(const fs::path& study_dir, int trial) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", trial);
  return study_dir / "trials" / name;
}

Expected<json> ReadStudyJson(const fs::path& dir) {
  Expected<std::string> text = core::ReadTextFile(dir / "study.json");
  if (!text.ok()) return Status::Error(dir.string() + ": not a study folder (no study.json)");
  try {
    json j = json::parse(*text);
    if (!j.contains("identity") || !j.contains("trials_total") || !j.contains("cells"))
      return Status::Error((dir / "study.json").string() + ": not a trisense study.json");
    return j;
  } catch (const json::exception& e) {
    return Status::Error((dir / "study.json").string() + ": not JSON: " + e.what());
  }
}

Expected<StudyOutcome> RunMonteCarlo(const MonteCarloOptions& o) {
  TS_RETURN_IF_ERROR(CheckSpec(o.spec));
  if (o.trial_executable.empty()) return Status::Error("no trial executable");
  const json identity = StudyIdentity(o.spec);
  std::error_code ec;
  fs::create_directories(o.out / "trials", ec);
  if (ec) return Status::Error(o.out.string() + ": cannot create folder: " + ec.message());
  Expected<DirLock> lock = DirLock::Acquire(o.out);
  if (!lock.ok()) return lock.status();
  TS_RETURN_IF_ERROR(CheckResumable(o, identity));
  TS_RETURN_IF_ERROR(WriteStudyJson(o, identity));

  const fs::path log_path = o.out / "trials.jsonl";
  Expected<TrialLog> log = ReadTrialLog(log_path);
  if (!log.ok()) return log.status();
  if (log->torn_tail) {
    if (o.warn) o.warn(log_path.string() + ": dropping a torn last line (an interrupted write)");
    fs::resize_file(log_path, log->whole_bytes, ec);
    if (ec) return Status::Error(log_path.string() + ": cannot truncate: " + ec.message());
  }
  const int total_all = o.spec.TotalTrials();
  std::vector<TrialRecord> records = log->records;
  std::set<int> done;
  StudyOutcome outcome;
  for (const TrialRecord& r : records) {
    if (r.trial < 0 || r.trial >= total_all || !o.shard.Has(r.trial) || done.count(r.trial))
      return Status::Error(log_path.string() + ": trial " + std::to_string(r.trial) +
                           " does not belong here or appears twice");
    done.insert(r.trial);
    outcome.failed += r.status != "ok";
  }
  std::vector<int> todo;
  for (int t = 0; t < total_all; ++t) {
    if (o.shard.Has(t)) {
      ++outcome.total;
      if (!done.count(t)) todo.push_back(t);
    }
  }
  outcome.resumed = static_cast<int>(done.size());

  const int threads =
      o.threads > 0 ? o.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  ProcessPool pool(threads);
  const double start = NowS();
  const auto report = [&] {
    if (o.progress)
      o.progress({static_cast<int>(done.size()), outcome.total, outcome.failed, outcome.resumed,
                  NowS() - start});
  };
  report();

  // A sweep over fusion keys alone fuses one survey per replicate in every
  // cell: it is simulated once (OUT/simulated/NNNNNN, the replicate's
  // number), and each of its trials is `run --simulated` on it.
  const bool share = SweepsFusionKeysOnly(o.spec);
  if (share) {
    std::stable_sort(todo.begin(), todo.end(), [&](int a, int b) {
      return a % o.spec.trials < b % o.spec.trials;
    });
  }
  enum class Survey { kNone, kRunning, kReady, kFailed };
  std::map<int, Survey> survey;
  std::map<int, std::string> survey_failure;
  std::map<int, int> trials_left;  // per replicate, not finished yet
  for (const int t : todo) ++trials_left[t % o.spec.trials];
  const auto survey_dir = [&](int replicate) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", replicate);
    return o.out / "simulated" / name;
  };
  const auto survey_done = [&](int replicate) { return survey_dir(replicate) / "simulated.ok"; };
  if (share) {
    for (const auto& [replicate, left] : trials_left) {
      if (fs::exists(survey_done(replicate))) survey[replicate] = Survey::kReady;
    }
  }

  const auto finish = [&](TrialRecord record) -> Status {
    const int replicate = record.trial % o.spec.trials;
    if (!o.keep_images) {
      // What only a viewer of this trial would want: the images and the
      // large files drawn from them (a trial is re-run with `trisense run`).
      const fs::path trial = TrialDir(o.out, record.trial);
      if (!share) fs::remove_all(trial / "dataset" / "camera" / "images", ec);
      fs::remove(trial / "fused" / "frame_overlays.csv", ec);
      fs::remove(trial / "fused" / "gpr_curtain.ply", ec);
      // A shared survey's images go with its last trial.
      if (share && --trials_left[replicate] == 0)
        fs::remove_all(survey_dir(replicate) / "dataset" / "camera" / "images", ec);
    }
    TS_RETURN_IF_ERROR(AppendTrial(log_path, record));
    done.insert(record.trial);
    outcome.failed += record.status != "ok";
    ++outcome.ran;
    records.push_back(std::move(record));
    report();
    return Status::Ok();
  };
  // The trial's scenario, written into `dir` under its own name (which the
  // run records); `bad` says the error is the scenario's (the trial is then
  // recorded as failed), not the disk's.
  const auto write_scenario = [&](const TrialPlan& plan, const fs::path& dir,
                                  bool* bad) -> Expected<fs::path> {
    std::vector<sim::Override> overrides = plan.overrides;
    overrides.push_back({"seed", std::to_string(plan.seed)});
    const Expected<sim::Scenario> scenario = LoadFusionScenario(o.spec.scenario, overrides);
    if (!scenario.ok()) {
      *bad = true;
      return scenario.status();
    }
    fs::create_directories(dir, ec);
    if (ec) return Status::Error(dir.string() + ": cannot create folder: " + ec.message());
    const fs::path yaml = dir / (scenario->name + ".yaml");
    TS_RETURN_IF_ERROR(core::WriteTextFile(yaml, sim::FormatScenario(*scenario)));
    return yaml;
  };
  // Starts the next job that can run: a trial whose survey is ready, or the
  // simulation a waiting trial needs. False when none can start now.
  std::deque<int> pending(todo.begin(), todo.end());
  std::map<int, TrialPlan> plans;
  const auto start_next = [&]() -> Expected<bool> {
    for (auto it = pending.begin(); it != pending.end(); ++it) {
      const TrialPlan plan = PlanTrial(o.spec, *it);
      const Survey state = share ? survey[plan.replicate] : Survey::kReady;
      if (state == Survey::kRunning) continue;
      if (state == Survey::kFailed) {
        TrialRecord r = BadScenario(plan, "");
        r.reason = survey_failure[plan.replicate];
        pending.erase(it);
        TS_RETURN_IF_ERROR(finish(std::move(r)));
        return true;
      }
      bool bad = false;
      if (state == Survey::kNone) {
        const fs::path dir = survey_dir(plan.replicate);
        const Expected<fs::path> yaml = write_scenario(plan, dir, &bad);
        if (bad) {
          survey[plan.replicate] = Survey::kFailed;
          survey_failure[plan.replicate] = "scenario: " + yaml.status().message();
          return true;
        }
        if (!yaml.ok()) return yaml.status();
        TS_RETURN_IF_ERROR(pool.Start(-1 - plan.replicate,
                                      {o.trial_executable, "simulate", yaml->string(), "--out",
                                       dir.string(), "--threads", "1", "--force"},
                                      dir / "simulate.log", {"OMP_NUM_THREADS=1"}));
        survey[plan.replicate] = Survey::kRunning;
        return true;
      }
      const int trial = *it;
      pending.erase(it);
      const fs::path dir = TrialDir(o.out, trial);
      fs::remove_all(dir, ec);
      const Expected<fs::path> yaml = write_scenario(plan, dir, &bad);
      if (bad) {
        TS_RETURN_IF_ERROR(finish(BadScenario(plan, yaml.status().message())));
        return true;
      }
      if (!yaml.ok()) return yaml.status();
      std::vector<std::string> argv = {o.trial_executable, "run", yaml->string(), "--out",
                                       dir.string(), "--threads", "1"};
      argv.insert(argv.end(), o.trial_args.begin(), o.trial_args.end());
      if (share) {
        argv.push_back("--simulated");
        argv.push_back(survey_dir(plan.replicate).string());
      }
      TS_RETURN_IF_ERROR(pool.Start(trial, argv, dir / "trial.log", {"OMP_NUM_THREADS=1"}));
      plans[trial] = plan;
      return true;
    }
    return false;
  };
  while (!pending.empty() || !pool.Empty()) {
    while (!pool.Full()) {
      Expected<bool> started = start_next();
      if (!started.ok()) return started.status();
      if (!*started) break;
    }
    if (pool.Empty()) continue;
    const FinishedProcess f = pool.WaitOne();
    if (f.id < 0) {
      // A shared survey's simulation ended.
      const int replicate = -1 - f.id;
      if (f.signal == 0 && f.exit_code == 0) {
        TS_RETURN_IF_ERROR(core::WriteTextFile(survey_done(replicate), ""));
        survey[replicate] = Survey::kReady;
      } else {
        survey[replicate] = Survey::kFailed;
        const std::string last = LastLine(survey_dir(replicate) / "simulate.log");
        survey_failure[replicate] =
            "simulation failed: " +
            (f.signal != 0 ? "signal " + std::to_string(f.signal)
                           : "exit code " + std::to_string(f.exit_code)) +
            (last.empty() ? "" : ": " + last);
      }
      continue;
    }
    const TrialPlan plan = plans.at(f.id);
    plans.erase(f.id);
    TS_RETURN_IF_ERROR(finish(Record(plan, f, TrialDir(o.out, f.id))));
  }

  std::vector<std::string> labels;
  for (int c = 0; c < o.spec.Cells(); ++c) labels.push_back(o.spec.CellLabel(c));
  std::sort(records.begin(), records.end(),
            [](const TrialRecord& a, const TrialRecord& b) { return a.trial < b.trial; });
  const json summary = BuildSummary(records, labels, outcome.total);
  TS_RETURN_IF_ERROR(core::WriteTextFile(o.out / "summary.json", summary.dump(2) + "\n"));
  TS_RETURN_IF_ERROR(core::WriteTextFile(o.out / "summary.md", SummaryMarkdown(summary)));
  return outcome;
}

}  // namespace trisense::eval
