#include "core/io/yaml_util.h"

#include <sstream>

#include <algorithm>
#include <cmath>

#include "core/io/file_util.h"

namespace trisense::core {

std::string YamlWhere(const std::string& file, const YAML::Node& node, const std::string& key) {
  const YAML::Mark mark = node.Mark();
  std::string where = file;
  if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
  return where + ": " + key;
}

Expected<YAML::Node> LoadYamlFile(const std::string& file) {
  Expected<std::string> text = ReadTextFile(file);
  if (!text.ok()) return text.status();
  try {
    return YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    return Status::Error(file + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax: " + e.msg);
  }
}

Status CheckYamlKeys(const std::string& file, const YAML::Node& map,
                     const std::vector<std::string>& allowed, const std::string& prefix) {
  if (!map.IsMap()) return Status::Error(YamlWhere(file, map, prefix) + ": expected a map");
  for (const auto& item : map) {
    const std::string key = item.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      return Status::Error(YamlWhere(file, item.first, prefix.empty() ? key : prefix + "." + key) +
                           ": unknown key");
  }
  return Status::Ok();
}

Expected<double> YamlDouble(const std::string& file, const YAML::Node& map,
                            const std::string& key) {
  const YAML::Node node = map[key];
  if (!node) return Status::Error(YamlWhere(file, map, key) + ": missing");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    return Status::Error(YamlWhere(file, node, key) + ": not a number");
  }
  if (!std::isfinite(v)) return Status::Error(YamlWhere(file, node, key) + ": not a finite number");
  return v;
}

Expected<int> YamlInt(const std::string& file, const YAML::Node& map, const std::string& key) {
  const YAML::Node node = map[key];
  if (!node) return Status::Error(YamlWhere(file, map, key) + ": missing");
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    return Status::Error(YamlWhere(file, node, key) + ": not an integer");
  }
}

Expected<std::vector<double>> YamlDoubles(const std::string& file, const YAML::Node& map,
                                          const std::string& key, size_t count) {
  const YAML::Node node = map[key];
  if (!node) return Status::Error(YamlWhere(file, map, key) + ": missing");
  if (!node.IsSequence() || node.size() != count) {
    return Status::Error(YamlWhere(file, node, key) + ": expected a list of " +
                         std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  try {
    for (const YAML::Node& v : node) out.push_back(v.as<double>());
  } catch (const YAML::Exception&) {
    return Status::Error(YamlWhere(file, node, key) + ": expected numbers");
  }
  for (double v : out) {
    if (!std::isfinite(v))
      return Status::Error(YamlWhere(file, node, key) + ": not a finite number");
  }
  return out;
}

std::vector<std::string> SplitDottedKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

void NestedYamlWriter::Add(const std::string& dotted_key, const std::string& value) {
  std::vector<std::string> parts = SplitDottedKey(dotted_key);
  const std::string leaf = parts.back();
  parts.pop_back();
  size_t common = 0;
  while (common < open_.size() && common < parts.size() && open_[common] == parts[common]) ++common;
  open_.resize(common);
  for (size_t i = common; i < parts.size(); ++i) {
    out_ += std::string(2 * i, ' ') + parts[i] + ":\n";
    open_.push_back(parts[i]);
  }
  out_ += std::string(2 * parts.size(), ' ') + leaf + ": " + value + "\n";
}

void NestedYamlWriter::AddTopLevel(const std::string& text) {
  open_.clear();
  out_ += text;
}

}  // namespace trisense::core
