#pragma once
// Reading typed values out of small YAML files (calib.yaml, rig.yaml, fusion
// configs) with errors that name the file, line and key.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "core/io/status.h"

namespace trisense::core {

// "file:line: key" for messages about `node` (line is 1-based).
std::string YamlWhere(const std::string& file, const YAML::Node& node, const std::string& key);

// Parses a whole YAML file; the error names the file and the line of the syntax error.
Expected<YAML::Node> LoadYamlFile(const std::string& file);

// Refuses a key of `map` that is not in `allowed` ("file:line: prefix.key:
// unknown key"), as the scenario loader does.
Status CheckYamlKeys(const std::string& file, const YAML::Node& map,
                     const std::vector<std::string>& allowed, const std::string& prefix = "");

// Numbers are finite: NaN and infinity are refused as "not a finite number".
Expected<double> YamlDouble(const std::string& file, const YAML::Node& map, const std::string& key);
Expected<int> YamlInt(const std::string& file, const YAML::Node& map, const std::string& key);
Expected<std::vector<double>> YamlDoubles(const std::string& file, const YAML::Node& map,
                                          const std::string& key, size_t count);

// "a.b.c" -> {"a", "b", "c"}.
std::vector<std::string> SplitDottedKey(const std::string& key);

// Dotted keys written as nested YAML maps, in the order given (keys of one
// section must come together): Add("a.b", "1"), Add("a.c", "2"), Add("d", "3")
// make "a:\n  b: 1\n  c: 2\nd: 3\n".
class NestedYamlWriter {
 public:
  explicit NestedYamlWriter(std::string header = "") : out_(std::move(header)) {}
  void Add(const std::string& dotted_key, const std::string& value);
  // Text at the top level, after closing the open sections.
  void AddTopLevel(const std::string& text);
  const std::string& text() const { return out_; }

 private:
  std::string out_;
  std::vector<std::string> open_;  // the sections the last key was in
};

}  // namespace trisense::core
