// DESIGN.md section 1's module rules, checked on every #include of the
// source tree (the linker checks the libraries; this catches a header-only
// include across a rule, which the repository-wide include path allows):
//   core/  never includes sim/ or eval/
//   sim/   includes of core/ only core/io and core/geometry; never eval/
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Include {
  std::string file;
  int line;
  std::string target;
};

// The quoted target of an #include line ("#  include  \"a/b.h\""), or empty.
std::string QuotedInclude(const std::string& line) {
  size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos || line[i] != '#') return "";
  i = line.find_first_not_of(" \t", i + 1);
  if (i == std::string::npos || line.compare(i, 7, "include") != 0) return "";
  const size_t open = line.find('"', i + 7);
  if (open == std::string::npos || line.find_first_not_of(" \t", i + 7) != open) return "";
  const size_t close = line.find('"', open + 1);
  return close == std::string::npos ? "" : line.substr(open + 1, close - open - 1);
}

std::vector<Include> IncludesUnder(const fs::path& dir) {
  std::vector<Include> out;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".cc" && ext != ".in")) continue;
    std::ifstream in(e.path());
    std::string text;
    int n = 0;
    while (std::getline(in, text)) {
      ++n;
      const std::string target = QuotedInclude(text);
      if (!target.empty())
        out.push_back({fs::relative(e.path(), dir.parent_path()).string(), n, target});
    }
  }
  return out;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

const fs::path kSource = TRISENSE_SOURCE_DIR;

TEST(ModuleRules, CoreIncludesNothingFromSimOrEval) {
  const std::vector<Include> includes = IncludesUnder(kSource / "core");
  ASSERT_GT(includes.size(), 100u);
  for (const Include& i : includes) {
    EXPECT_FALSE(StartsWith(i.target, "sim/") || StartsWith(i.target, "eval/"))
        << i.file << ":" << i.line << " includes " << i.target;
  }
}

TEST(ModuleRules, SimUsesOnlyCoreIoAndGeometryAndNeverEval) {
  const std::vector<Include> includes = IncludesUnder(kSource / "sim");
  ASSERT_GT(includes.size(), 30u);
  for (const Include& i : includes) {
    const bool core = StartsWith(i.target, "core/");
    EXPECT_FALSE(core && !StartsWith(i.target, "core/io/") &&
                 !StartsWith(i.target, "core/geometry/"))
        << i.file << ":" << i.line << " includes " << i.target
        << " (sim may use core/io and core/geometry only)";
    EXPECT_FALSE(StartsWith(i.target, "eval/"))
        << i.file << ":" << i.line << " includes " << i.target;
  }
}

TEST(ModuleRules, ACrossingIncludeIsFound) {
  // The check itself can fail: a file that breaks the rule is caught.
  const fs::path dir =
      fs::temp_directory_path() / ("module_rules_" + std::to_string(::getpid())) / "core";
  fs::create_directories(dir / "x");
  std::ofstream(dir / "x" / "bad.cc") << "#include <vector>\n  #include \"sim/world/world.h\"\n";
  const std::vector<Include> includes = IncludesUnder(dir);
  fs::remove_all(dir.parent_path());
  ASSERT_EQ(includes.size(), 1u);
  EXPECT_EQ(includes[0].target, "sim/world/world.h");
  EXPECT_EQ(includes[0].line, 2);
}

}  // namespace
