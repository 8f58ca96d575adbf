#include "core/fusion/fusion_options.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <type_traits>

#include "core/io/csv.h"
#include "core/io/yaml_util.h"

namespace trisense::core {

namespace {

template <class T>
const char* TypeName() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  if constexpr (std::is_same_v<T, int>) return "int";
  if constexpr (std::is_same_v<T, double>) return "number";
  return "text";
}

template <class T>
std::string FormatValue(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_same_v<T, int>) {
    return std::to_string(value);
  } else if constexpr (std::is_same_v<T, double>) {
    return FormatDouble(value);
  } else {
    YAML::Emitter e;
    e << YAML::DoubleQuoted << value;
    return e.c_str();
  }
}

// Sets the key named `key` from `node`; `where` prefixes the messages.
class KeySetter {
 public:
  KeySetter(const std::string& key, const YAML::Node& node, const std::string& where,
            std::string prefix = "")
      : key_(key), node_(node), where_(where), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const KeySpec& k, T& field) {
    if (found_ || prefix_ + k.name != key_) return;
    found_ = true;
    status_ = Parse(k, field);
  }
  template <class S>
  void Group(const char* name, S& sub) {
    if (found_) return;
    KeySetter inner(key_, node_, where_, prefix_ + name + ".");
    S::Keys(sub, inner);
    found_ = inner.found_;
    status_ = inner.status_;
  }
  bool found() const { return found_; }
  const Status& status() const { return status_; }

 private:
  template <class T>
  Status Parse(const KeySpec& k, T& field) const {
    const std::string text = node_.IsScalar() ? node_.Scalar() : "";
    if (!node_.IsScalar()) return Status::Error(where_ + ": expected a single value");
    try {
      if constexpr (std::is_same_v<T, std::string>) {
        field = text;
        return Status::Ok();
      } else {
        const T v = node_.as<T>();
        if constexpr (!std::is_same_v<T, bool>) {
          if (!std::isfinite(static_cast<double>(v)) || v < k.lo || v > k.hi)
            return Status::Error(where_ + ": must be " + DescribeRange(k) + " (got " + text + ")");
        }
        field = v;
        return Status::Ok();
      }
    } catch (const YAML::Exception&) {
    }
    const char* expected = std::is_same_v<T, bool>  ? "true or false"
                           : std::is_same_v<T, int> ? "an integer"
                                                    : "a number";
    return Status::Error(where_ + ": expected " + expected + " (got '" + text + "')");
  }

  const std::string& key_;
  const YAML::Node& node_;
  const std::string& where_;
  std::string prefix_;
  bool found_ = false;
  Status status_ = Status::Ok();
};

// Every key with its type, value, unit and documentation.
class KeyLister {
 public:
  explicit KeyLister(std::vector<FusionKeyDoc>* out, std::string prefix = "")
      : out_(out), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const KeySpec& k, const T& field) {
    std::string doc = k.doc;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
      doc += "; " + DescribeRange(k);
    out_->push_back({prefix_ + k.name, TypeName<T>(), FormatValue(field), k.unit, doc});
  }
  template <class S>
  void Group(const char* name, const S& sub) {
    KeyLister inner(out_, prefix_ + name + ".");
    S::Keys(sub, inner);
  }

 private:
  std::vector<FusionKeyDoc>* out_;
  std::string prefix_;
};

std::vector<FusionKeyDoc> ListKeys(const FusionOptions& o) {
  std::vector<FusionKeyDoc> docs;
  KeyLister lister(&docs);
  FusionOptions::Keys(o, lister);
  return docs;
}

std::string Suggest(const std::string& key) {
  std::vector<std::string> known;
  for (const FusionKeyDoc& d : ListKeys(FusionOptions())) known.push_back(d.key);
  return DidYouMean(key, known);
}

Status SetKey(FusionOptions* o, const std::string& key, const YAML::Node& node,
              const std::string& where) {
  KeySetter setter(key, node, where);
  FusionOptions::Keys(*o, setter);
  if (!setter.found()) return Status::Error(where + ": unknown key" + Suggest(key));
  return setter.status();
}

// Walks a config's maps down to its values: (dotted key, value node, where).
Status Flatten(const std::string& file, const YAML::Node& map, const std::string& prefix,
               FusionOptions* o) {
  for (const auto& item : map) {
    const std::string name = item.first.IsScalar() ? item.first.Scalar() : "(not a name)";
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const std::string where = YamlWhere(file, item.first, key);
    if (!item.first.IsScalar()) return Status::Error(where + ": unknown key");
    if (item.second.IsMap()) {
      TS_RETURN_IF_ERROR(Flatten(file, item.second, key, o));
    } else {
      TS_RETURN_IF_ERROR(SetKey(o, key, item.second, where));
    }
  }
  return Status::Ok();
}

}  // namespace

Status SetFusionKey(FusionOptions* options, const std::string& key, const std::string& value) {
  YAML::Node node;
  try {
    node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    return Status::Error(key + ": value is not YAML: " + e.msg);
  }
  if (node.IsNull()) node = YAML::Node(value);
  return SetKey(options, key, node, key);
}

Expected<FusionOptions> ReadFusionOptions(const std::filesystem::path& path) {
  const std::string file = path.string();
  Expected<YAML::Node> root = LoadYamlFile(file);
  if (!root.ok()) return root.status();
  FusionOptions o;
  if (root->IsNull()) return o;
  if (!root->IsMap()) return Status::Error(file + ": expected a map of fusion keys");
  TS_RETURN_IF_ERROR(Flatten(file, *root, "", &o));
  const Status checked = o.Check();
  if (!checked.ok()) return Status::Error(file + ": " + checked.message());
  return o;
}

std::string FormatFusionOptions(const FusionOptions& options) {
  NestedYamlWriter yaml(
      "# the resolved fusion configuration: every key, defaults included "
      "(`trisense fuse --config` reads it back)\n");
  for (const FusionKeyDoc& d : ListKeys(options)) yaml.Add(d.key, d.default_value);
  return yaml.text();
}

std::vector<FusionKeyDoc> FusionKeyDocs() { return ListKeys(FusionOptions()); }

}  // namespace trisense::core
