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

}  // namespace trisense::core
