// Reads the Google Benchmark JSON files of one `make bench` run and prints
// the ratios the speed guards are stated in, each from the median of the
// repetitions where there were several. With --append, the run's row (date,
// commit, machine, ratios) is appended to the history CSV and the table of
// docs/benchmarks.md is regenerated from the whole history:
//
//   ratios [--append bench/results.csv --docs docs/benchmarks.md
//           --commit SHA --machine TEXT] build/bench/results/*.json
//   ratios --append bench/results.csv --docs docs/benchmarks.md  (docs only)
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using json = nlohmann::json;

// Every benchmark's entry by its run name (without the /real_time or
// /manual_time suffix), the median where there are aggregates.
class Results {
 public:
  bool Read(const char* path) {
    std::ifstream in(path);
    json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded() || !doc.contains("benchmarks")) {
      std::fprintf(stderr, "ratios: %s: not a Google Benchmark JSON file\n", path);
      return false;
    }
    for (const json& b : doc["benchmarks"]) {
      const std::string aggregate = b.value("aggregate_name", "");
      if (!aggregate.empty() && aggregate != "median") continue;
      std::string name = b.value("run_name", b.value("name", ""));
      for (const char* suffix : {"/manual_time", "/real_time"}) {
        if (const size_t at = name.rfind(suffix); at != std::string::npos) name.erase(at);
      }
      if (const size_t at = name.find("/iterations:"); at != std::string::npos) name.erase(at);
      if (!aggregate.empty() || !by_name_.count(name)) by_name_[name] = b;
    }
    return true;
  }
  // Wall time in seconds.
  std::optional<double> Seconds(const std::string& name) const {
    const json* b = Find(name);
    if (!b) return std::nullopt;
    static const std::map<std::string, double> kUnit = {
        {"ns", 1e-9}, {"us", 1e-6}, {"ms", 1e-3}, {"s", 1.0}};
    return (*b)["real_time"].get<double>() * kUnit.at(b->value("time_unit", "ns"));
  }
  std::optional<double> Counter(const std::string& name, const std::string& counter) const {
    const json* b = Find(name);
    if (!b || !b->contains(counter)) return std::nullopt;
    return (*b)[counter].get<double>();
  }

 private:
  const json* Find(const std::string& name) const {
    const auto it = by_name_.find(name);
    if (it == by_name_.end() || it->second.value("error_occurred", false)) return nullptr;
    return &it->second;
  }
  std::map<std::string, json> by_name_;
};

std::optional<double> Ratio(std::optional<double> a, std::optional<double> b) {
  if (!a || !b || *b == 0.0) return std::nullopt;
  return *a / *b;
}

// One guarded figure: its CSV column, what it is, its bound.
struct Guard {
  const char* column;
  const char* what;
  const char* bound;
  std::optional<double> value;
};

std::vector<Guard> Guards(const Results& r) {
  return {
      {"render_x", "render / primary rays, 640x480 (BM_RenderFrame)", "<= 2.0",
       Ratio(r.Seconds("BM_RenderFrame/640/480"), r.Seconds("BM_EmbreePrimaryRays/640/480"))},
      {"exposed_render_x", "exposed render / primary rays (BM_RenderFrameExposed)", "",
       Ratio(r.Seconds("BM_RenderFrameExposed/640/480"),
             r.Seconds("BM_EmbreePrimaryRays/640/480"))},
      {"vo_x", "whole VO / ORB extraction, per frame (BM_VoSequence)", "<= 2",
       Ratio(r.Seconds("BM_VoSequence/640/480"), r.Seconds("BM_OrbExtract/640/480"))},
      {"optimise_over_vo", "optimise / VO stage, paper_bridge (BM_FusionStage)", "<= 0.25",
       Ratio(r.Seconds("BM_FusionStage/optimize"), r.Seconds("BM_FusionStage/vo"))},
      {"trial_realtime_x", "survey / trial on one core, paper_bridge (BM_Trial)", ">= 3",
       r.Counter("BM_Trial/paper_bridge", "realtime_x")},
      {"long_deck_s_per_m_x", "trial s per metre, long_deck / paper_bridge (BM_Trial)", "<= 1.3",
       Ratio(r.Counter("BM_Trial/long_deck", "s_per_m"),
             r.Counter("BM_Trial/paper_bridge", "s_per_m"))},
      {"plans_paper_bridge_s", "deck plans of paper_bridge, s (BM_Plans)", "",
       r.Seconds("BM_Plans/paper_bridge")},
      {"plans_long_deck_s", "deck plans of long_deck, s (BM_Plans)", "",
       r.Seconds("BM_Plans/long_deck")},
  };
}

std::string Cell(std::optional<double> v) {
  if (!v) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", *v);
  return buf;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// The history with this run's row appended (a header first if it is new;
// no row with `add_row` false), and docs/benchmarks.md's table from every row.
bool Append(const std::string& csv, const std::string& docs, const std::string& commit,
            std::string machine, const std::vector<Guard>& guards, bool add_row) {
  for (char& c : machine)
    if (c == ',') c = ';';
  std::vector<std::string> lines;
  {
    std::ifstream in(csv);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) lines.push_back(line);
  }
  std::string header = "date,commit,machine";
  for (const Guard& g : guards) header += std::string(",") + g.column;
  if (lines.empty()) lines.push_back(header);
  if (lines.front() != header) {
    std::fprintf(stderr, "ratios: %s: its header is not this build's (%s)\n", csv.c_str(),
                 header.c_str());
    return false;
  }
  if (add_row) {
    char date[16];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
    std::string row = std::string(date) + "," + commit + "," + machine;
    for (const Guard& g : guards) row += "," + Cell(g.value);
    lines.push_back(row);
    std::ofstream out(csv + ".part");
    for (const std::string& line : lines) out << line << "\n";
    out.close();
    if (!out || std::rename((csv + ".part").c_str(), csv.c_str()) != 0) {
      std::fprintf(stderr, "ratios: %s: cannot write\n", csv.c_str());
      return false;
    }
  }
  std::ofstream md(docs + ".part");
  md << "# Benchmarks\n\n"
        "Generated by `make bench` from `bench/results.csv` (one row a run: its date,\n"
        "commit and machine); do not edit by hand. `make bench` runs every Google\n"
        "Benchmark executable in `build/bench/` `BENCH_REPETITIONS` times (medians)\n"
        "and keeps their JSON in `build/bench/results/`:\n\n"
        "- `bench_camera`: Embree's bare primary rays against the whole render of\n"
        "  the same frame (`BM_RenderFrameExposed`: the frame as a survey takes it,\n"
        "  its samples spread over the exposure's poses);\n"
        "- `bench_vo`: ORB extraction against the whole VO over the same 40 frames;\n"
        "- `bench_gpr`: the B-scan;\n"
        "- `bench_fusion`: a whole trial on one core as a study runs it\n"
        "  (`BM_Trial/<scenario>`) and each fusion stage alone on paper_bridge\n"
        "  (`BM_FusionStage/<stage>`);\n"
        "- `bench_plans`: the deck plans of one fused survey (`BM_Plans/<scenario>`)\n"
        "  and their scoring against the truth (`BM_ScorePlans/<scenario>`).\n\n"
        "The guards (a run outside a bound is a regression to look at):\n\n";
  md << "| figure | column | bound |\n|---|---|---|\n";
  for (const Guard& g : guards)
    md << "| " << g.what << " | `" << g.column << "` | " << (*g.bound ? g.bound : "-") << " |\n";
  md << "\n## History\n\n|";
  const std::vector<std::string> columns = Split(header);
  for (const std::string& c : columns) md << " " << c << " |";
  md << "\n|";
  for (size_t i = 0; i < columns.size(); ++i) md << (i < 3 ? "---|" : "---:|");
  md << "\n";
  for (size_t i = 1; i < lines.size(); ++i) {
    md << "|";
    for (const std::string& f : Split(lines[i])) md << " " << f << " |";
    md << "\n";
  }
  md.close();
  if (!md || std::rename((docs + ".part").c_str(), docs.c_str()) != 0) {
    std::fprintf(stderr, "ratios: %s: cannot write\n", docs.c_str());
    return false;
  }
  std::fprintf(stderr, "ratios: %s%s; %s regenerated\n", csv.c_str(),
               add_row ? " gained a row" : " read", docs.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string csv, docs, commit = "unknown", machine = "unknown";
  Results r;
  int files = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string* option = a == "--append"    ? &csv
                          : a == "--docs"    ? &docs
                          : a == "--commit"  ? &commit
                          : a == "--machine" ? &machine
                                             : nullptr;
    if (option) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "ratios: %s needs a value\n", a.c_str());
        return 2;
      }
      *option = argv[++i];
      continue;
    }
    if (!r.Read(argv[i])) return 2;
    ++files;
  }
  if ((files == 0 && csv.empty()) || csv.empty() != docs.empty()) {
    std::fprintf(stderr,
                 "usage: ratios [--append CSV --docs MD --commit SHA --machine TEXT] "
                 "RESULTS.json...\n"
                 "       ratios --append CSV --docs MD   (the docs from the history alone)\n");
    return 2;
  }
  const std::vector<Guard> guards = Guards(r);
  if (files == 0) return Append(csv, docs, commit, machine, guards, false) ? 0 : 1;
  std::printf("| %-56s | %8s | %-7s |\n|---|---:|---|\n", "figure", "value", "bound");
  for (const Guard& g : guards) {
    if (g.value)
      std::printf("| %-56s | %8.2f | %-7s |\n", g.what, *g.value, g.bound);
    else
      std::printf("| %-56s | %8s | %-7s |\n", g.what, "missing", g.bound);
  }
  if (!csv.empty() && !Append(csv, docs, commit, machine, guards, true)) return 1;
  return 0;
}
