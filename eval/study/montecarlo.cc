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
#include "eval/json_file/json_file.h"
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
    Expected<nlohmann::ordered_json> metrics = ReadJsonFile(metrics_path);
    if (metrics.ok() && metrics->is_object()) {
      r.metrics = std::move(*metrics);
      r.status = r.metrics.value("status", std::string("failed"));
      r.reason = r.metrics.value("reason", std::string());
      if (r.status != "ok" && r.reason.empty()) r.reason = "failed without a reason";
      if (r.status != "ok") r.status = "failed";
      return r;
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
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

fs::path TrialDir(const fs::path& study_dir, int trial) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", trial);
  return study_dir / "trials" / name;
}

Expected<json> ReadStudyJson(const fs::path& dir) {
  if (!fs::exists(dir / "study.json"))
    return Status::Error(dir.string() + ": not a study folder (no study.json)");
  Expected<nlohmann::ordered_json> read = ReadJsonFile(dir / "study.json");
  if (!read.ok()) return read.status();
  json j = *read;
  if (!j.is_object() || !j.contains("identity") || !j.contains("trials_total") ||
      !j.contains("cells"))
    return Status::Error((dir / "study.json").string() + ": not a trisense study.json");
  return j;
}

namespace {

// One study's run after its checks: the trials still to do, run as child
// processes in a pool; with a sweep over fusion keys alone, each
// replicate's survey is simulated once (OUT/simulated/NNNNNN) and its
// trials are `run --simulated` on it. Every finished trial is appended to
// trials.jsonl at once, so an interrupted study resumes where it stopped.
class StudyRun {
 public:
  StudyRun(const MonteCarloOptions& o, fs::path log_path, std::vector<TrialRecord> records)
      : o_(o),
        log_path_(std::move(log_path)),
        records_(std::move(records)),
        share_(SweepsFusionKeysOnly(o.spec)),
        pool_(o.threads > 0 ? o.threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()))) {}

  // The trials of the log are this shard's, each once; the rest are to do.
  Status Resume() {
    const int total_all = o_.spec.TotalTrials();
    for (const TrialRecord& r : records_) {
      if (r.trial < 0 || r.trial >= total_all || !o_.shard.Has(r.trial) || done_.count(r.trial))
        return Status::Error(log_path_.string() + ": trial " + std::to_string(r.trial) +
                             " does not belong here or appears twice");
      done_.insert(r.trial);
      outcome_.failed += r.status != "ok";
    }
    std::vector<int> todo;
    for (int t = 0; t < total_all; ++t) {
      if (o_.shard.Has(t)) {
        ++outcome_.total;
        if (!done_.count(t)) todo.push_back(t);
      }
    }
    outcome_.resumed = static_cast<int>(done_.size());
    if (share_) {
      // A replicate's trials together, so its survey's images go early.
      std::stable_sort(todo.begin(), todo.end(),
                       [&](int a, int b) { return a % o_.spec.trials < b % o_.spec.trials; });
      for (const int t : todo) ++trials_left_[t % o_.spec.trials];
      for (const auto& [replicate, left] : trials_left_) {
        if (fs::exists(SurveyDone(replicate))) survey_[replicate] = Survey::kReady;
      }
    }
    pending_.assign(todo.begin(), todo.end());
    return Status::Ok();
  }

  Expected<StudyOutcome> Run() {
    start_ = NowS();
    Report();
    while (!pending_.empty() || !pool_.Empty()) {
      while (!pool_.Full()) {
        Expected<bool> started = StartNext();
        if (!started.ok()) return started.status();
        if (!*started) break;
      }
      if (pool_.Empty()) continue;
      const FinishedProcess f = pool_.WaitOne();
      if (f.id < 0) {
        TS_RETURN_IF_ERROR(SurveyEnded(f));
        continue;
      }
      const TrialPlan plan = plans_.at(f.id);
      plans_.erase(f.id);
      TS_RETURN_IF_ERROR(Finish(Record(plan, f, TrialDir(o_.out, f.id))));
    }
    TS_RETURN_IF_ERROR(WriteSummary());
    return outcome_;
  }

 private:
  enum class Survey { kNone, kRunning, kReady, kFailed };

  void Report() const {
    if (o_.progress)
      o_.progress({static_cast<int>(done_.size()), outcome_.total, outcome_.failed,
                   outcome_.resumed, NowS() - start_});
  }

  fs::path SurveyDir(int replicate) const {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d", replicate);
    return o_.out / "simulated" / name;
  }
  fs::path SurveyDone(int replicate) const { return SurveyDir(replicate) / "simulated.ok"; }

  Status Finish(TrialRecord record) {
    std::error_code ec;
    const int replicate = record.trial % o_.spec.trials;
    if (!o_.keep_images) {
      // What only a viewer of this trial would want: the large files drawn
      // from its images, which were never written (a trial is re-run with
      // `trisense run`).
      const fs::path trial = TrialDir(o_.out, record.trial);
      fs::remove(trial / "fused" / "frame_overlays.csv", ec);
      fs::remove(trial / "fused" / "gpr_curtain.ply", ec);
      // A shared survey's images go with its last trial.
      if (share_ && --trials_left_[replicate] == 0)
        fs::remove_all(SurveyDir(replicate) / "dataset" / "camera" / "images", ec);
    }
    TS_RETURN_IF_ERROR(AppendTrial(log_path_, record));
    done_.insert(record.trial);
    outcome_.failed += record.status != "ok";
    ++outcome_.ran;
    records_.push_back(std::move(record));
    Report();
    return Status::Ok();
  }

  // The trial's scenario, written into `dir` under its own name (which the
  // run records); `bad` says the error is the scenario's (the trial is then
  // recorded as failed), not the disk's.
  Expected<fs::path> WriteScenario(const TrialPlan& plan, const fs::path& dir, bool* bad) const {
    std::vector<sim::Override> overrides = plan.overrides;
    overrides.push_back({"seed", std::to_string(plan.seed)});
    const Expected<sim::Scenario> scenario = LoadFusionScenario(o_.spec.scenario, overrides);
    if (!scenario.ok()) {
      *bad = true;
      return scenario.status();
    }
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return Status::Error(dir.string() + ": cannot create folder: " + ec.message());
    const fs::path yaml = dir / (scenario->name + ".yaml");
    TS_RETURN_IF_ERROR(core::WriteTextFile(yaml, sim::FormatScenario(*scenario)));
    return yaml;
  }

  // Starts the next job that can run: a trial whose survey is ready, or the
  // simulation a waiting trial needs. False when none can start now.
  Expected<bool> StartNext() {
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
      const TrialPlan plan = PlanTrial(o_.spec, *it);
      const Survey state = share_ ? survey_[plan.replicate] : Survey::kReady;
      if (state == Survey::kRunning) continue;
      if (state == Survey::kFailed) {
        TrialRecord r = BadScenario(plan, "");
        r.reason = survey_failure_[plan.replicate];
        pending_.erase(it);
        TS_RETURN_IF_ERROR(Finish(std::move(r)));
        return true;
      }
      if (state == Survey::kNone) {
        TS_RETURN_IF_ERROR(StartSurvey(plan));
        return true;
      }
      const int trial = *it;
      pending_.erase(it);
      TS_RETURN_IF_ERROR(StartTrial(trial, plan));
      return true;
    }
    return false;
  }

  Status StartSurvey(const TrialPlan& plan) {
    const fs::path dir = SurveyDir(plan.replicate);
    bool bad = false;
    const Expected<fs::path> yaml = WriteScenario(plan, dir, &bad);
    if (bad) {
      survey_[plan.replicate] = Survey::kFailed;
      survey_failure_[plan.replicate] = "scenario: " + yaml.status().message();
      return Status::Ok();
    }
    if (!yaml.ok()) return yaml.status();
    TS_RETURN_IF_ERROR(pool_.Start(-1 - plan.replicate,
                                   {o_.trial_executable, "simulate", yaml->string(), "--out",
                                    dir.string(), "--threads", "1", "--force"},
                                   dir / "simulate.log", {"OMP_NUM_THREADS=1"}));
    survey_[plan.replicate] = Survey::kRunning;
    return Status::Ok();
  }

  Status StartTrial(int trial, const TrialPlan& plan) {
    const fs::path dir = TrialDir(o_.out, trial);
    std::error_code ec;
    fs::remove_all(dir, ec);
    bool bad = false;
    const Expected<fs::path> yaml = WriteScenario(plan, dir, &bad);
    if (bad) return Finish(BadScenario(plan, yaml.status().message()));
    if (!yaml.ok()) return yaml.status();
    std::vector<std::string> argv = {
        o_.trial_executable, "run", yaml->string(), "--out", dir.string(), "--threads", "1"};
    argv.insert(argv.end(), o_.trial_args.begin(), o_.trial_args.end());
    if (share_) {
      argv.push_back("--simulated");
      argv.push_back(SurveyDir(plan.replicate).string());
    } else if (!o_.keep_images) {
      argv.push_back("--discard-images");  // never written, instead of deleted after
    }
    TS_RETURN_IF_ERROR(pool_.Start(trial, argv, dir / "trial.log", {"OMP_NUM_THREADS=1"}));
    plans_[trial] = plan;
    return Status::Ok();
  }

  // A shared survey's simulation ended (process id -1 - replicate).
  Status SurveyEnded(const FinishedProcess& f) {
    const int replicate = -1 - f.id;
    if (f.signal == 0 && f.exit_code == 0) {
      TS_RETURN_IF_ERROR(core::WriteTextFile(SurveyDone(replicate), ""));
      survey_[replicate] = Survey::kReady;
      return Status::Ok();
    }
    survey_[replicate] = Survey::kFailed;
    const std::string last = LastLine(SurveyDir(replicate) / "simulate.log");
    survey_failure_[replicate] = "simulation failed: " +
                                 (f.signal != 0 ? "signal " + std::to_string(f.signal)
                                                : "exit code " + std::to_string(f.exit_code)) +
                                 (last.empty() ? "" : ": " + last);
    return Status::Ok();
  }

  Status WriteSummary() {
    std::vector<std::string> labels;
    for (int c = 0; c < o_.spec.Cells(); ++c) labels.push_back(o_.spec.CellLabel(c));
    std::sort(records_.begin(), records_.end(),
              [](const TrialRecord& a, const TrialRecord& b) { return a.trial < b.trial; });
    const json summary = BuildSummary(records_, labels, outcome_.total);
    TS_RETURN_IF_ERROR(core::WriteTextFile(o_.out / "summary.json", summary.dump(2) + "\n"));
    return core::WriteTextFile(o_.out / "summary.md", SummaryMarkdown(summary));
  }

  const MonteCarloOptions& o_;
  const fs::path log_path_;
  std::vector<TrialRecord> records_;
  const bool share_;
  ProcessPool pool_;
  std::set<int> done_;
  StudyOutcome outcome_;
  double start_ = 0.0;
  std::deque<int> pending_;
  std::map<int, TrialPlan> plans_;  // the running trials'
  std::map<int, Survey> survey_;    // per replicate, with share_
  std::map<int, std::string> survey_failure_;
  std::map<int, int> trials_left_;  // per replicate, not finished yet
};

}  // namespace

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
  StudyRun run(o, log_path, log->records);
  TS_RETURN_IF_ERROR(run.Resume());
  return run.Run();
}

}  // namespace trisense::eval
