#include "sim/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/option_keys.h"
#include "core/io/yaml_util.h"
#include "sim/scenario/scenario_keys.h"

namespace trisense::sim {

using core::Expected;
using core::Status;

using scenario_keys::ChoiceList;
using scenario_keys::ChoicesOf;
using scenario_keys::Field;
using scenario_keys::LandmarkFields;
using scenario_keys::Range;
using scenario_keys::ScenarioFields;
using scenario_keys::Type;

namespace {

// Letters, digits, _ and . only: what a key or a metric.stat name may hold.
bool IsKeyName(const std::string& name) {
  return !name.empty() && name.find_first_not_of(
                              "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                              "0123456789_.") == std::string::npos;
}

std::vector<std::string> AllKeys() {
  std::vector<std::string> keys;
  for (const auto& f : ScenarioFields()) keys.push_back(f.key);
  keys.push_back("landmarks");
  for (const auto& f : LandmarkFields()) keys.push_back("landmarks.N." + f.key);
  return keys;
}

std::string Suggest(const std::string& key) { return core::DidYouMean(key, AllKeys()); }

bool IsSectionOf(const std::string& prefix) {
  for (const auto& f : ScenarioFields()) {
    if (f.key.size() > prefix.size() && f.key.compare(0, prefix.size(), prefix) == 0 &&
        f.key[prefix.size()] == '.') {
      return true;
    }
  }
  return false;
}

template <typename Owner>
const Field<Owner>* FindField(const std::vector<Field<Owner>>& fields, const std::string& key) {
  for (const auto& f : fields) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

// Parsing state: the source name and which keys came from --set.
class Parser {
 public:
  Parser(std::string origin, std::map<std::string, std::string> overridden)
      : origin_(std::move(origin)), overridden_(std::move(overridden)) {}

  // "file:line: key" or "--set key=value: key".
  std::string Where(const YAML::Node& node, const std::string& key) const {
    // A key that was set, one inside a section that was set, or a section
    // holding a key that was set.
    for (const auto& [k, arg] : overridden_) {
      if (key == k || key.rfind(k + ".", 0) == 0 || k.rfind(key + ".", 0) == 0)
        return "--set " + arg + ": " + key;
    }
    const YAML::Mark mark = node.Mark();
    return origin_ + (mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : "") + ": " + key;
  }

  Status CheckKnown(const YAML::Node& node, const std::string& prefix) const {
    if (!node.IsMap()) {
      return Status::Error(Where(node, prefix.empty() ? "(top level)" : prefix) +
                           ": expected a map of keys");
    }
    for (const auto& item : node) {
      if (!item.first.IsScalar())
        return Status::Error(Where(item.first, prefix.empty() ? "(top level)" : prefix) +
                             ": expected a key name");
      const std::string name = item.first.Scalar();
      const std::string key = prefix.empty() ? name : prefix + "." + name;
      if (key == "landmarks") {
        TS_RETURN_IF_ERROR(CheckLandmarks(item.second));
      } else if (key == "gates") {
        TS_RETURN_IF_ERROR(CheckGates(item.second));
      } else if (key == "fusion") {
        TS_RETURN_IF_ERROR(CheckFusion(item.second, key));
      } else if (FindField(ScenarioFields(), key) != nullptr) {
        if (!item.second.IsScalar())
          return Status::Error(Where(item.second, key) + ": expected a single value");
      } else if (IsSectionOf(key)) {
        TS_RETURN_IF_ERROR(CheckKnown(item.second, key));
      } else {
        return Status::Error(Where(item.first, key) + ": unknown key" + Suggest(key));
      }
    }
    return Status::Ok();
  }

  Status CheckLandmarks(const YAML::Node& node) const {
    if (!node.IsSequence())
      return Status::Error(Where(node, "landmarks") + ": expected a list of plates");
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string prefix = "landmarks." + std::to_string(i);
      if (!node[i].IsMap())
        return Status::Error(Where(node[i], prefix) + ": expected a map of plate keys");
      for (const auto& item : node[i]) {
        if (!item.first.IsScalar())
          return Status::Error(Where(item.first, prefix) + ": expected a key name");
        const std::string name = item.first.Scalar();
        if (FindField(LandmarkFields(), name) == nullptr) {
          return Status::Error(Where(item.first, prefix + "." + name) + ": unknown key" +
                               Suggest("landmarks.N." + name));
        }
      }
    }
    return Status::Ok();
  }

  // fusion: maps of keys down to single values (the core checks the keys).
  Status CheckFusion(const YAML::Node& node, const std::string& prefix) const {
    if (node.IsNull()) return Status::Ok();
    if (!node.IsMap())
      return Status::Error(Where(node, prefix) + ": expected a map of fusion keys");
    for (const auto& item : node) {
      if (!item.first.IsScalar())
        return Status::Error(Where(item.first, prefix) + ": expected a key name");
      const std::string& name = item.first.Scalar();
      if (!IsKeyName(name))
        return Status::Error(Where(item.first, prefix) +
                             ": a fusion key is a name (letters, digits, _ and .)");
      const std::string key = prefix + "." + name;
      if (item.second.IsMap()) {
        TS_RETURN_IF_ERROR(CheckFusion(item.second, key));
      } else if (!item.second.IsScalar()) {
        return Status::Error(Where(item.second, key) + ": expected a single value");
      }
    }
    return Status::Ok();
  }

  void ReadFusion(const YAML::Node& node, const std::string& prefix,
                  std::vector<FusionSetting>* out) const {
    if (!node.IsMap()) return;
    for (const auto& item : node) {
      const std::string key =
          prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
      if (item.second.IsMap())
        ReadFusion(item.second, key, out);
      else
        out->push_back({key, item.second.Scalar(), Where(item.second, "fusion." + key)});
    }
  }

  // gates: {metric.stat: {max: v}, success_rate: {min: v}}
  Status CheckGates(const YAML::Node& node) const {
    if (!node.IsMap())
      return Status::Error(Where(node, "gates") + ": expected a map of metric.stat: {min|max: v}");
    for (const auto& item : node) {
      if (!item.first.IsScalar())
        return Status::Error(Where(item.first, "gates") + ": expected a metric.stat name");
      const std::string name = item.first.Scalar();
      if (!IsKeyName(name))
        return Status::Error(Where(item.first, "gates") +
                             ": a gate is named metric.stat (letters, digits, _ and .)");
      const std::string key = "gates." + name;
      if (!item.second.IsMap() || item.second.size() == 0)
        return Status::Error(Where(item.second, key) + ": expected {max: value} or {min: value}");
      for (const auto& bound : item.second) {
        const std::string which = bound.first.IsScalar() ? bound.first.Scalar() : "";
        if (which != "min" && which != "max")
          return Status::Error(Where(bound.first, key + "." + which) +
                               ": unknown key (a gate takes min and max)");
        double v = 0.0;
        try {
          v = bound.second.as<double>();
        } catch (const YAML::Exception&) {
          return Status::Error(Where(bound.second, key + "." + which) + ": expected a number");
        }
        if (!std::isfinite(v))
          return Status::Error(Where(bound.second, key + "." + which) + ": must be finite");
      }
    }
    return Status::Ok();
  }

  template <typename Owner>
  Status Read(const YAML::Node& node, const Field<Owner>& field, const std::string& key,
              Owner& owner) const {
    const std::string text = node.Scalar();
    try {
      switch (field.type) {
        case Type::kBool:
          *static_cast<bool*>(field.member(owner)) = node.as<bool>();
          return Status::Ok();
        case Type::kUint64: {
          if (!text.empty() && text[0] == '-') throw YAML::Exception(node.Mark(), "negative");
          const std::uint64_t v = node.as<std::uint64_t>();
          if (v >= (1ULL << 63)) throw YAML::Exception(node.Mark(), "too large");
          *static_cast<std::uint64_t*>(field.member(owner)) = v;
          return Status::Ok();
        }
        case Type::kInt: {
          const int v = node.as<int>();
          if (!field.range.Contains(v)) return OutOfRange(node, key, field.range, text);
          *static_cast<int*>(field.member(owner)) = v;
          return Status::Ok();
        }
        case Type::kDouble: {
          const double v = node.as<double>();
          if (!field.range.Contains(v)) return OutOfRange(node, key, field.range, text);
          *static_cast<double*>(field.member(owner)) = v;
          return Status::Ok();
        }
        case Type::kChoice: {
          const std::vector<std::string>& choices = ChoicesOf(field.key);
          if (std::find(choices.begin(), choices.end(), text) == choices.end()) break;
          *static_cast<std::string*>(field.member(owner)) = text;
          return Status::Ok();
        }
      }
    } catch (const YAML::Exception&) {
    }
    const std::string expected = field.type == Type::kBool     ? "true or false"
                                 : field.type == Type::kDouble ? "a number"
                                 : field.type == Type::kInt    ? "an integer"
                                 : field.type == Type::kChoice ? "one of " + ChoiceList(field.key)
                                                               : "an integer in [0, 2^63)";
    return Status::Error(Where(node, key) + ": expected " + expected + " (got '" + text + "')");
  }

  Status OutOfRange(const YAML::Node& node, const std::string& key, const Range& range,
                    const std::string& text) const {
    return Status::Error(Where(node, key) + ": must be " + range.Describe() + " (got " + text +
                         ")");
  }

  Status ReadAll(const YAML::Node& root, Scenario& s) const {
    for (const auto& field : ScenarioFields()) {
      YAML::Node node = root;
      bool present = true;
      for (const std::string& part : core::SplitDottedKey(field.key)) {
        if (!node.IsMap() || !node[part]) {
          present = false;
          break;
        }
        node.reset(node[part]);
      }
      // A key may be written whole at the top level (`landmarks.wear: 0.3`:
      // landmarks is the list of plates), but not both ways.
      if (const YAML::Node whole = root[field.key];
          whole && field.key.find('.') != std::string::npos) {
        if (present)
          return Status::Error(Where(whole, field.key) + ": set twice (dotted and nested)");
        node.reset(whole);
        present = true;
      }
      if (present) TS_RETURN_IF_ERROR(Read(node, field, field.key, s));
    }
    const YAML::Node lms = root["landmarks"];
    if (!lms || lms.size() == 0) {
      return Status::Error(Where(root, "landmarks") +
                           ": missing: a scenario needs at least one plate");
    }
    for (size_t i = 0; i < lms.size(); ++i) {
      LandmarkConfig lm;
      const std::string prefix = "landmarks." + std::to_string(i) + ".";
      for (const auto& field : LandmarkFields()) {
        const YAML::Node v = lms[i][field.key];
        if (v) {
          TS_RETURN_IF_ERROR(Read(v, field, prefix + field.key, lm));
        } else if (field.key != "thickness_m") {
          return Status::Error(Where(lms[i], prefix + field.key) + ": missing");
        }
      }
      s.landmarks.push_back(lm);
    }
    if (const YAML::Node fusion = root["fusion"]) ReadFusion(fusion, "", &s.fusion.settings);
    // What --set gave comes last, so that it wins over the file's own.
    std::stable_partition(s.fusion.settings.begin(), s.fusion.settings.end(),
                          [](const FusionSetting& f) { return f.where.rfind("--set ", 0) != 0; });
    for (const auto& item : root["gates"]) {
      GateSpec g{item.first.as<std::string>(), std::nullopt, std::nullopt};
      if (item.second["min"]) g.min = item.second["min"].as<double>();
      if (item.second["max"]) g.max = item.second["max"].as<double>();
      s.gates.push_back(g);
    }
    return Status::Ok();
  }

  // Cross-key checks: the geometry must make a survey.
  Status Validate(const YAML::Node& root, const Scenario& s) const {
    const auto node_of = [&](const std::string& key) {
      YAML::Node node = root;
      for (const std::string& part : core::SplitDottedKey(key)) {
        if (!node.IsMap() || !node[part]) return root;
        node.reset(node[part]);
      }
      return node;
    };
    const auto fail = [&](const std::string& key, const std::string& what) {
      return Status::Error(Where(node_of(key), key) + ": " + what);
    };
    const double half_w = 0.5 * s.deck.width_m;
    for (size_t i = 0; i < s.landmarks.size(); ++i) {
      const LandmarkConfig& lm = s.landmarks[i];
      const std::string key = "landmarks." + std::to_string(i);
      const YAML::Node node = root["landmarks"][i];
      const double c = std::cos(lm.yaw_deg * M_PI / 180.0);
      const double sn = std::sin(lm.yaw_deg * M_PI / 180.0);
      for (int corner = 0; corner < 4; ++corner) {
        const double u = (corner == 1 || corner == 2 ? 0.5 : -0.5) * lm.length_m;
        const double v = (corner >= 2 ? 0.5 : -0.5) * lm.width_m;
        const double x = lm.x_m + c * u - sn * v;
        const double y = lm.y_m + sn * u + c * v;
        if (x < 0.0 || x > s.deck.length_m || y < -half_w || y > half_w) {
          return Status::Error(Where(node, key) + ": plate lies off the deck (corner at x=" +
                               core::FormatDouble(x) + ", y=" + core::FormatDouble(y) + " m)");
        }
      }
      for (size_t j = 0; j < i; ++j) {
        const LandmarkConfig& other = s.landmarks[j];
        const double d = std::hypot(lm.x_m - other.x_m, lm.y_m - other.y_m);
        const double r =
            0.5 * (std::hypot(lm.length_m, lm.width_m) + std::hypot(other.length_m, other.width_m));
        if (d < r) {
          return Status::Error(Where(node, key) + ": plate overlaps or touches landmarks." +
                               std::to_string(j));
        }
      }
      if (s.camera.height_m <= lm.thickness_m + 0.05) {
        return fail("camera.height_m", "camera must be above the deck and its plates (got " +
                                           core::FormatDouble(s.camera.height_m) + " m)");
      }
    }
    const TrajectoryConfig& t = s.trajectory;
    if (t.end_x_m - t.start_x_m < 0.5) {
      return fail("trajectory.end_x_m", "must be at least 0.5 m beyond trajectory.start_x_m");
    }
    if (t.start_x_m < 0.0 || t.end_x_m > s.deck.length_m) {
      return fail(t.start_x_m < 0.0 ? "trajectory.start_x_m" : "trajectory.end_x_m",
                  "passes must lie on the deck (x in [0, deck.length_m])");
    }
    const double last_y = t.line_y_m + (t.passes - 1) * t.pass_spacing_m;
    if (std::abs(t.line_y_m) > half_w || std::abs(last_y) > half_w) {
      return fail("trajectory.line_y_m", "passes must lie on the deck (|y| <= deck.width_m / 2)");
    }
    if (s.gpr.time_zero_ns >= s.gpr.range_ns) {
      return fail("gpr.time_zero_ns", "must be inside the window gpr.range_ns");
    }
    if (s.gpr.bits != 8 && s.gpr.bits != 16 && s.gpr.bits != 32) {
      return fail("gpr.bits", "must be 8, 16 or 32 (got " + std::to_string(s.gpr.bits) + ")");
    }
    if (s.deck.vertical_curve_m != 0.0 && std::abs(s.deck.vertical_curve_m) < 50.0) {
      return fail("deck.vertical_curve_m",
                  "a vertical curve's radius must be at least 50 m either way (0: none)");
    }
    const RebarConfig& r = s.deck.rebar;
    if (r.top_cover_m + 2.0 * r.diameter_m >=
        s.deck.slab_thickness_m - r.bottom_cover_m - r.diameter_m) {
      return fail("deck.rebar.top_cover_m", "the two rebar mats do not fit in the slab");
    }
    return Status::Ok();
  }

 private:
  std::string origin_;
  std::map<std::string, std::string> overridden_;
};

// Sets `key` (dotted, may index landmarks) in the YAML tree to `value`.
Status ApplyOverride(YAML::Node root, const Override& o) {
  const std::string arg = o.key + "=" + o.value;
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    return Status::Error("--set " + arg + ": value is not YAML: " + e.msg);
  }
  const std::vector<std::string> parts = core::SplitDottedKey(o.key);
  // The keys every plate shares sit beside the list of plates, written whole.
  if (parts.size() == 2 && parts[0] == "landmarks" && FindField(ScenarioFields(), o.key)) {
    root[o.key] = value;
    return Status::Ok();
  }
  if (parts.size() >= 2 && parts[0] == "landmarks") {
    const YAML::Node list = root["landmarks"];
    size_t index = 0;
    try {
      index = std::stoul(parts[1]);
    } catch (const std::exception&) {
      return Status::Error("--set " + arg + ": expected landmarks.N.key with N a plate index");
    }
    if (!list || !list.IsSequence() || index >= list.size()) {
      return Status::Error("--set " + arg + ": no plate " + parts[1] + " in the scenario");
    }
    if (parts.size() != 3 || FindField(LandmarkFields(), parts[2]) == nullptr) {
      return Status::Error("--set " + arg + ": unknown key" +
                           Suggest("landmarks.N." + (parts.size() > 2 ? parts[2] : "")));
    }
    YAML::Node plate = list[index];
    plate[parts[2]] = value;
    return Status::Ok();
  }
  const bool fusion_key = parts.size() >= 2 && parts[0] == "fusion";
  if (o.key != "landmarks" && !fusion_key && FindField(ScenarioFields(), o.key) == nullptr) {
    return Status::Error("--set " + arg + ": unknown key" + Suggest(o.key));
  }
  // Walk down, creating sections as needed.
  std::vector<YAML::Node> chain = {root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(chain.back()[parts[i]]);
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
  return Status::Ok();
}

}  // namespace

Expected<Override> ParseOverride(const std::string& argument) {
  const size_t eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Status::Error("--set " + argument + ": expected key=value");
  }
  return Override{argument.substr(0, eq), argument.substr(eq + 1)};
}

Expected<std::uint64_t> ParseSeed(const std::string& text, const std::string& option) {
  const auto bad = [&] {
    return Status::Error(option + " " + text + ": a seed is an integer in [0, 2^63)");
  };
  if (text.empty() || text.size() > 19) return bad();
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return bad();
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v >= (1ULL << 63)) return bad();
  return v;
}

Expected<Scenario> LoadScenarioText(const std::string& text, const std::string& origin,
                                    const std::vector<Override>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error(origin + ":" + std::to_string(e.mark.line + 1) +
                         ": YAML syntax: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::map<std::string, std::string> overridden;
  if (root.IsMap()) {
    for (const Override& o : overrides) {
      TS_RETURN_IF_ERROR(ApplyOverride(root, o));
      overridden[o.key] = o.key + "=" + o.value;
    }
  }
  const Parser parser(origin, overridden);
  TS_RETURN_IF_ERROR(parser.CheckKnown(root, ""));
  Scenario scenario;
  TS_RETURN_IF_ERROR(parser.ReadAll(root, scenario));
  TS_RETURN_IF_ERROR(parser.Validate(root, scenario));
  return scenario;
}

Expected<Scenario> LoadScenario(const std::string& path, const std::vector<Override>& overrides) {
  if (path.empty()) {
    Expected<Scenario> s =
        LoadScenarioText(BuiltinScenarioText(), "paper_bridge (built-in)", overrides);
    if (s.ok()) s->name = "paper_bridge";
    return s;
  }
  Expected<std::string> text = core::ReadTextFile(path);
  if (!text.ok()) return text.status();
  Expected<Scenario> s = LoadScenarioText(*text, path, overrides);
  if (s.ok()) s->name = std::filesystem::path(path).stem().string();
  return s;
}

Scenario Idealised(Scenario s) {
  const Scenario d;
  s.rig.calib_error_m = d.rig.calib_error_m;
  s.rig.calib_error_deg = d.rig.calib_error_deg;
  s.camera.calib_error_px = d.camera.calib_error_px;
  s.camera.calib_error_k1 = d.camera.calib_error_k1;
  s.camera.calib_error_k2 = d.camera.calib_error_k2;
  s.camera.calib_error_p1 = d.camera.calib_error_p1;
  s.camera.calib_error_p2 = d.camera.calib_error_p2;
  s.camera.rolling_shutter_s = d.camera.rolling_shutter_s;
  s.camera.jpeg_quality = d.camera.jpeg_quality;
  s.camera.defocus_px = d.camera.defocus_px;
  s.deck.texture.oil_spot_count = d.deck.texture.oil_spot_count;
  // The idealised world's deck is the plane z = 0.
  s.deck.cross_slope = d.deck.cross_slope;
  s.deck.crown_y_m = d.deck.crown_y_m;
  s.deck.grade = d.deck.grade;
  s.deck.vertical_curve_m = d.deck.vertical_curve_m;
  s.deck.joint_step_m = d.deck.joint_step_m;
  s.camera.timestamp_jitter_s = d.camera.timestamp_jitter_s;
  s.camera.dropped_frame_rate = d.camera.dropped_frame_rate;
  s.camera.exposure_s = d.camera.exposure_s;
  s.camera.gain_jitter = d.camera.gain_jitter;
  s.camera.vignetting = d.camera.vignetting;
  s.lighting.cart_shadow = d.lighting.cart_shadow;
  s.deck.texture.wet_fraction = d.deck.texture.wet_fraction;
  s.deck.texture.patch_count = d.deck.texture.patch_count;
  s.deck.eps_r_sigma = d.deck.eps_r_sigma;
  s.plate_finish = d.plate_finish;
  s.gpr.ringing = d.gpr.ringing;
  s.gpr.clutter = d.gpr.clutter;
  return s;
}

}  // namespace trisense::sim
