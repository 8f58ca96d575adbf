// Reads the Google Benchmark JSON files of one `make bench` run and prints
// the ratios the speed targets are stated in (README "Speed"), each from the
// median of the repetitions where there were several:
//
//   ratios build/bench/results/*.json
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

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

void Row(const char* what, std::optional<double> value, const char* target) {
  if (value)
    std::printf("| %-56s | %8.2f | %-6s |\n", what, *value, target);
  else
    std::printf("| %-56s | %8s | %-6s |\n", what, "missing", target);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ratios RESULTS.json...\n");
    return 2;
  }
  Results r;
  for (int i = 1; i < argc; ++i) {
    if (!r.Read(argv[i])) return 2;
  }
  std::printf("| %-56s | %8s | %-6s |\n|---|---:|---|\n", "ratio", "value", "target");
  Row("render / primary rays, 640x480 (BM_RenderFrame)",
      Ratio(r.Seconds("BM_RenderFrame/640/480"), r.Seconds("BM_EmbreePrimaryRays/640/480")),
      "<= 1.5");
  Row("exposed render / primary rays (BM_RenderFrameExposed)",
      Ratio(r.Seconds("BM_RenderFrameExposed/640/480"),
            r.Seconds("BM_EmbreePrimaryRays/640/480")),
      "");
  Row("whole VO / ORB extraction, per frame (BM_VoSequence)",
      Ratio(r.Seconds("BM_VoSequence/640/480"), r.Seconds("BM_OrbExtract/640/480")), "<= 2");
  Row("optimise / VO stage, paper_bridge (BM_FusionStage)",
      Ratio(r.Seconds("BM_FusionStage/optimize"), r.Seconds("BM_FusionStage/vo")), "<= 0.25");
  Row("survey / trial on one core, paper_bridge (BM_Trial)",
      r.Counter("BM_Trial/paper_bridge", "realtime_x"), ">= 3");
  Row("trial s per metre, long_deck / paper_bridge (BM_Trial)",
      Ratio(r.Counter("BM_Trial/long_deck", "s_per_m"),
            r.Counter("BM_Trial/paper_bridge", "s_per_m")),
      "<= 1.3");
  return 0;
}
