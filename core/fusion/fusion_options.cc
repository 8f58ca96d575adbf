#include "core/fusion/fusion_options.h"

#include <functional>
#include <map>

#include "core/io/yaml_util.h"

namespace trisense::core {

Expected<FusionOptions> ReadFusionOptions(const std::filesystem::path& path) {
  const std::string file = path.string();
  Expected<YAML::Node> root = LoadYamlFile(file);
  if (!root.ok()) return root.status();
  FusionOptions o;
  if (root->IsNull()) return o;
  if (!root->IsMap()) return Status::Error(file + ": expected a map of fusion keys");
  // Each key and the field it sets.
  const std::map<std::string, std::function<Status(const YAML::Node&, const std::string&)>> keys = {
      {"use_plate_size",
       [&](const YAML::Node& n, const std::string& where) {
         try {
           o.use_plate_size = n.as<bool>();
           return Status::Ok();
         } catch (const YAML::Exception&) {
           return Status::Error(where + ": expected true or false");
         }
       }},
      {"vo_import",
       [&](const YAML::Node& n, const std::string& where) {
         if (!n.IsScalar()) return Status::Error(where + ": expected a folder");
         o.vo_import = n.Scalar();
         return Status::Ok();
       }},
  };
  for (const auto& item : *root) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : "(not a name)";
    const std::string where = YamlWhere(file, item.first, key);
    const auto it = keys.find(key);
    if (it == keys.end()) return Status::Error(where + ": unknown key");
    TS_RETURN_IF_ERROR(it->second(item.second, where));
  }
  return o;
}

}  // namespace trisense::core
