#include "core/io/yaml_util.h"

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

Expected<double> YamlDouble(const std::string& file, const YAML::Node& map,
                            const std::string& key) {
  const YAML::Node node = map[key];
  if (!node) return Status::Error(YamlWhere(file, map, key) + ": missing");
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return Status::Error(YamlWhere(file, node, key) + ": not a number");
  }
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
  return out;
}

}  // namespace trisense::core
