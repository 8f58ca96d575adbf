// No function of core/, sim/, eval/ or bench/ runs over 80 lines, key tables
// aside (kTables): a long function is split into named steps.
//
// How a function is counted: a definition opens with '{' at namespace depth
// (namespace braces do not count, nor class, struct, enum or union bodies)
// on a line whose code ends a signature (a ')' then const, noexcept,
// override or a trailing return type) or holds the brace alone; its length
// runs from that line to its matching '}', both included. Comments, string
// and character literals are blanked first, so their braces do not count.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr int kMaxLines = 80;

// Tables of keys, one line per key, whose length is the number of keys.
const std::set<std::string> kTables = {"ScenarioFields"};

struct LongFunction {
  std::string file;
  int line = 0;
  int lines = 0;
  std::string signature;
};

std::string Blanked(const std::string& line) {
  static const std::regex comment("//.*"), text(R"("([^"\\]|\\.)*")"), chr(R"('([^'\\]|\\.)*')");
  std::string s = std::regex_replace(line, comment, "");
  s = std::regex_replace(s, text, "\"\"");
  return std::regex_replace(s, chr, "''");
}

std::vector<LongFunction> LongFunctionsIn(const fs::path& file, const std::string& name) {
  static const std::regex namespace_line(R"(^\s*(namespace|extern)\b)");
  static const std::regex type_body(R"(^\s*(class|struct|enum|union)\b)");
  static const std::regex signature_end(
      R"(\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>]+)?\s*\{|^\s*\{)");
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::vector<LongFunction> out;
  int depth = 0, namespaces = 0, start = -1, start_depth = 0;
  for (int i = 0; i < static_cast<int>(lines.size()); ++i) {
    const std::string s = Blanked(lines[i]);
    for (const char ch : s) {
      if (ch == '{') {
        const bool opens_namespace = std::regex_search(s, namespace_line);
        if (start < 0 && depth == namespaces && !opens_namespace &&
            std::regex_search(s, signature_end) && !std::regex_search(s, type_body)) {
          start = i;
          start_depth = depth;
        }
        if (opens_namespace) ++namespaces;
        ++depth;
      } else if (ch == '}') {
        --depth;
        if (start >= 0 && depth == start_depth) {
          const int n = i - start + 1;
          int sig = start;
          while (sig > 0 && lines[sig].find('(') == std::string::npos) --sig;
          if (n > kMaxLines) out.push_back({name, sig + 1, n, lines[sig]});
          start = -1;
        }
        if (depth < namespaces) namespaces = depth;
      }
    }
  }
  return out;
}

bool IsTable(const LongFunction& f) {
  for (const std::string& t : kTables) {
    if (f.signature.find(t + "(") != std::string::npos) return true;
  }
  return false;
}

TEST(FunctionLength, NoneOverEightyLinesButKeyTables) {
  const fs::path root = TRISENSE_SOURCE_DIR;
  int files = 0;
  std::vector<LongFunction> found;
  for (const char* dir : {"core", "sim", "eval", "bench"}) {
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cc" && ext != ".h")) continue;
      ++files;
      for (const LongFunction& f : LongFunctionsIn(e.path(), fs::relative(e.path(), root).string()))
        found.push_back(f);
    }
  }
  EXPECT_GT(files, 100);
  int tables = 0;
  for (const LongFunction& f : found) {
    if (IsTable(f)) {
      ++tables;
      continue;
    }
    ADD_FAILURE() << f.file << ":" << f.line << ": " << f.lines << " lines: " << f.signature;
  }
  EXPECT_LE(tables, static_cast<int>(kTables.size()));
}

// The counter itself, on a file written for it: a 3-line function is short,
// an 82-line one is long, a namespace or a struct body is no function.
TEST(FunctionLength, TheCounterCountsDefinitionsOnly) {
  const fs::path file = fs::temp_directory_path() / "trisense_function_length_probe.cc";
  {
    std::ofstream out(file);
    out << "namespace a {\nstruct S {\n  int x = 0;\n};\nint Short() {\n  return 1;\n}\n";
    out << "int Long(int v) {\n";
    for (int i = 0; i < 80; ++i) out << "  v += " << i << ";  // {\n";
    out << "}\n}  // namespace a\n";
  }
  const std::vector<LongFunction> found = LongFunctionsIn(file, "probe.cc");
  fs::remove(file);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].lines, 82);
  EXPECT_EQ(found[0].line, 8);
}

}  // namespace
