#include "sim/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>

#include "core/io/csv.h"
#include "core/io/file_util.h"
#include "core/io/yaml_util.h"

namespace trisense::sim {

using core::Expected;
using core::Status;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Allowed values of a numeric key; open ends exclude the bound.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? v <= lo : v < lo) return false;
    if (hi_open ? v >= hi : v > hi) return false;
    return true;
  }
  std::string Describe() const {
    const auto num = [](double v) { return core::FormatDouble(v); };
    if (hi == kInf) return std::string(lo_open ? "> " : ">= ") + num(lo);
    if (lo == -kInf) return std::string(hi_open ? "< " : "<= ") + num(hi);
    return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
  }
};

Range Positive() { return {0.0, kInf, true, false}; }
Range NonNegative() { return {0.0, kInf, false, false}; }
Range Between(double lo, double hi) { return {lo, hi, false, false}; }
Range Any() { return {}; }
// (lo, hi]
Range LeftOpen(double lo, double hi) { return {lo, hi, true, false}; }
// [lo, hi)
Range RightOpen(double lo, double hi) { return {lo, hi, false, true}; }

enum class Type { kDouble, kInt, kBool, kUint64, kChoice };

// The values a kChoice key takes (its range stands for none).
const std::vector<std::string>& ChoicesOf(const std::string& key) {
  static const std::map<std::string, std::vector<std::string>> choices = {
      {"deck.finish", {"broom", "tined", "smooth"}}};
  static const std::vector<std::string> none;
  const auto it = choices.find(key);
  return it == choices.end() ? none : it->second;
}

// One scenario key: where it lives in the struct, its type, range and meaning.
template <typename Owner>
struct Field {
  std::string key;
  Type type;
  std::function<void*(Owner&)> member;
  Range range;
  std::string unit;
  std::string doc;
};

#define TS_FIELD(OWNER, KEY, TYPE, MEMBER, RANGE, UNIT, DOC)                       \
  Field<OWNER> {                                                                   \
    KEY, Type::TYPE, [](OWNER& o) -> void* { return &o.MEMBER; }, RANGE, UNIT, DOC \
  }

const std::vector<Field<Scenario>>& ScenarioFields() {
  static const std::vector<Field<Scenario>> fields = {
      TS_FIELD(Scenario, "seed", kUint64, seed, NonNegative(), "", "seed of every random stream"),
      TS_FIELD(Scenario, "deck.length_m", kDouble, deck.length_m, Positive(), "m",
               "deck length along x"),
      TS_FIELD(Scenario, "deck.width_m", kDouble, deck.width_m, Positive(), "m",
               "deck width across (y from -w/2 to w/2)"),
      TS_FIELD(Scenario, "deck.eps_r", kDouble, deck.eps_r, Between(1.0, 81.0), "",
               "relative permittivity of the concrete"),
      TS_FIELD(Scenario, "deck.slab_thickness_m", kDouble, deck.slab_thickness_m, Positive(), "m",
               "depth of the slab bottom"),
      TS_FIELD(Scenario, "deck.conductivity_s_per_m", kDouble, deck.conductivity_s_per_m,
               Between(0.0, 1.0), "S/m", "concrete conductivity (GPR attenuation)"),
      TS_FIELD(Scenario, "deck.eps_r_sigma", kDouble, deck.eps_r_sigma, Between(0.0, 0.3), "",
               "relative sd of eps_r along the deck, correlated over about 1 m"),
      TS_FIELD(Scenario, "deck.finish", kChoice, deck.finish, Any(), "",
               "surface finish: broom (aggregate and grit), tined (transverse grooves 9.5-28.5 "
               "mm apart), smooth (trowelled: faint texture)"),
      TS_FIELD(Scenario, "deck.texture_contrast", kDouble, deck.texture_contrast,
               Between(0.0, 3.0), "", "contrast of the aggregate and grit (1: the shipped texture)"),
      TS_FIELD(Scenario, "deck.rebar.top_cover_m", kDouble, deck.rebar.top_cover_m, Positive(), "m",
               "depth of the top of the top mat's bars"),
      TS_FIELD(Scenario, "deck.rebar.bottom_cover_m", kDouble, deck.rebar.bottom_cover_m,
               Positive(), "m", "cover of the bottom mat above the slab bottom"),
      TS_FIELD(Scenario, "deck.rebar.spacing_m", kDouble, deck.rebar.spacing_m, Positive(), "m",
               "bar spacing in each direction"),
      TS_FIELD(Scenario, "deck.rebar.diameter_m", kDouble, deck.rebar.diameter_m,
               Between(0.004, 0.05), "m", "bar diameter"),
      TS_FIELD(Scenario, "deck.rebar.jitter_m", kDouble, deck.rebar.jitter_m, NonNegative(), "m",
               "bar placement tolerance (sd)"),
      TS_FIELD(Scenario, "deck.texture.crack_count", kInt, deck.texture.crack_count,
               Between(0, 200), "", "hairline cracks on the deck"),
      TS_FIELD(Scenario, "deck.texture.joint_spacing_m", kDouble, deck.texture.joint_spacing_m,
               NonNegative(), "m", "transverse joints every this many metres (0: none)"),
      TS_FIELD(Scenario, "deck.texture.stain_contrast", kDouble, deck.texture.stain_contrast,
               Between(0.0, 0.5), "", "relative brightness swing of large stains"),
      TS_FIELD(Scenario, "deck.texture.wet_fraction", kDouble, deck.texture.wet_fraction,
               Between(0.0, 0.8), "", "share of the deck darkened by wet spots"),
      TS_FIELD(Scenario, "deck.texture.patch_count", kInt, deck.texture.patch_count,
               Between(0, 100), "", "repair patches: smooth, lighter rectangles"),
      TS_FIELD(Scenario, "landmarks.wear", kDouble, plate_finish.wear, Between(0.0, 1.0), "",
               "wear of every plate's paint: 0 new; 1 faded red, greyed black, dirt spots"),
      TS_FIELD(Scenario, "landmarks.glare", kDouble, plate_finish.glare, Between(0.0, 2.0), "",
               "specular glare of the sun off the plate tops (peak, relative to white)"),
      TS_FIELD(Scenario, "lighting.sun_elevation_deg", kDouble, lighting.sun_elevation_deg,
               Between(5.0, 90.0), "deg", "sun elevation above the horizon"),
      TS_FIELD(Scenario, "lighting.sun_azimuth_deg", kDouble, lighting.sun_azimuth_deg,
               Between(-180.0, 180.0), "deg", "direction towards the sun, deck frame, +x to +y"),
      TS_FIELD(Scenario, "lighting.cart_shadow", kDouble, lighting.cart_shadow, Between(0.0, 0.95),
               "", "share of the light the shadow of the cart, its mast and camera takes away"),
      TS_FIELD(Scenario, "trajectory.passes", kInt, trajectory.passes, Between(1, 50), "",
               "straight passes joined by U-turns"),
      TS_FIELD(Scenario, "trajectory.speed_mps", kDouble, trajectory.speed_mps, Between(0.01, 3.0),
               "m/s", "mean speed on the straights"),
      TS_FIELD(Scenario, "trajectory.start_x_m", kDouble, trajectory.start_x_m, Any(), "m",
               "x where the first pass starts"),
      TS_FIELD(Scenario, "trajectory.end_x_m", kDouble, trajectory.end_x_m, Any(), "m",
               "x where the passes turn"),
      TS_FIELD(Scenario, "trajectory.line_y_m", kDouble, trajectory.line_y_m, Any(), "m",
               "y of the first pass"),
      TS_FIELD(Scenario, "trajectory.pass_spacing_m", kDouble, trajectory.pass_spacing_m,
               Between(-1.0, 1.0), "m", "lateral shift from one pass to the next"),
      TS_FIELD(Scenario, "trajectory.turn_radius_m", kDouble, trajectory.turn_radius_m,
               Between(0.2, 5.0), "m", "radius of the U-turn arcs"),
      TS_FIELD(Scenario, "trajectory.turn_speed_factor", kDouble, trajectory.turn_speed_factor,
               LeftOpen(0.0, 1.0), "", "speed in turns relative to speed_mps"),
      TS_FIELD(Scenario, "trajectory.speed_jitter", kDouble, trajectory.speed_jitter,
               Between(0.0, 0.5), "", "relative sd of the speed"),
      TS_FIELD(Scenario, "trajectory.lateral_wander_m", kDouble, trajectory.lateral_wander_m,
               Between(0.0, 0.5), "m", "rms lateral wander of the cart"),
      TS_FIELD(Scenario, "trajectory.wander_wavelength_m", kDouble, trajectory.wander_wavelength_m,
               Between(0.2, 100.0), "m", "typical wavelength of the wander"),
      TS_FIELD(Scenario, "trajectory.tilt_jitter_deg", kDouble, trajectory.tilt_jitter_deg,
               Between(0.0, 5.0), "deg", "rms roll and pitch of the cart body"),
      TS_FIELD(Scenario, "camera.width_px", kInt, camera.width_px, Between(16, 8192), "px",
               "image width"),
      TS_FIELD(Scenario, "camera.height_px", kInt, camera.height_px, Between(16, 8192), "px",
               "image height"),
      TS_FIELD(Scenario, "camera.hfov_deg", kDouble, camera.hfov_deg, RightOpen(1.0, 150.0), "deg",
               "horizontal field of view"),
      TS_FIELD(Scenario, "camera.fps", kDouble, camera.fps, LeftOpen(0.0, 1000.0), "Hz",
               "frame rate of the camera clock"),
      TS_FIELD(Scenario, "camera.height_m", kDouble, camera.height_m, LeftOpen(0.0, 20.0), "m",
               "camera centre above the deck"),
      TS_FIELD(Scenario, "camera.pitch_deg", kDouble, camera.pitch_deg, Between(-30.0, 30.0), "deg",
               "forward tilt of the optical axis from straight down"),
      TS_FIELD(Scenario, "camera.noise_sigma", kDouble, camera.noise_sigma, Between(0.0, 50.0),
               "DN", "sensor noise in 8-bit digital numbers"),
      TS_FIELD(Scenario, "camera.k1", kDouble, camera.k1, Between(-0.5, 0.5), "",
               "radial distortion r^2"),
      TS_FIELD(Scenario, "camera.k2", kDouble, camera.k2, Between(-0.5, 0.5), "",
               "radial distortion r^4"),
      TS_FIELD(Scenario, "camera.p1", kDouble, camera.p1, Between(-0.05, 0.05), "",
               "tangential distortion"),
      TS_FIELD(Scenario, "camera.p2", kDouble, camera.p2, Between(-0.05, 0.05), "",
               "tangential distortion"),
      TS_FIELD(Scenario, "camera.supersampling", kInt, camera.supersampling, Between(1, 8), "",
               "samples per pixel along each axis"),
      TS_FIELD(Scenario, "camera.dropped_frame_rate", kDouble, camera.dropped_frame_rate,
               Between(0.0, 0.5), "", "probability that a frame is lost"),
      TS_FIELD(Scenario, "camera.timestamp_jitter_s", kDouble, camera.timestamp_jitter_s,
               Between(0.0, 0.1), "s", "sd of the frame timestamps"),
      TS_FIELD(Scenario, "camera.calib_error_px", kDouble, camera.calib_error_px,
               Between(0.0, 50.0), "px",
               "sd of fx, fy, cx, cy in calib.yaml against the rendering camera"),
      TS_FIELD(Scenario, "camera.calib_error_k1", kDouble, camera.calib_error_k1,
               Between(0.0, 0.5), "", "sd of k1 in calib.yaml against the rendering camera"),
      TS_FIELD(Scenario, "camera.gain_jitter", kDouble, camera.gain_jitter, Between(0.0, 0.5), "",
               "sd of the frame-to-frame gain (auto exposure), relative"),
      TS_FIELD(Scenario, "camera.vignetting", kDouble, camera.vignetting, Between(0.0, 0.9), "",
               "brightness lost at the image corners, relative (1 - v (r / r_corner)^2)"),
      TS_FIELD(Scenario, "camera.exposure_s", kDouble, camera.exposure_s, Between(0.0, 0.2), "s",
               "exposure time: motion blur from the cart's motion during it"),
      TS_FIELD(Scenario, "encoder.pulses_per_m", kDouble, encoder.pulses_per_m, Between(10.0, 1e6),
               "1/m", "encoder resolution"),
      TS_FIELD(Scenario, "encoder.scale_error", kDouble, encoder.scale_error, Between(-0.2, 0.2),
               "", "relative error of the wheel calibration"),
      TS_FIELD(Scenario, "encoder.scale_sigma", kDouble, encoder.scale_sigma, Between(0.0, 0.2),
               "", "1 sigma of the wheel's calibration as the crew knows it (rig.yaml)"),
      TS_FIELD(Scenario, "encoder.slip_rate_per_m", kDouble, encoder.slip_rate_per_m,
               Between(0.0, 10.0), "1/m", "slip and skid events per metre on straights"),
      TS_FIELD(Scenario, "encoder.slip_max_m", kDouble, encoder.slip_max_m, Between(0.0, 0.2), "m",
               "largest slip (under- or over-count)"),
      TS_FIELD(Scenario, "encoder.turn_slip_factor", kDouble, encoder.turn_slip_factor,
               Between(0.0, 100.0), "", "slip rate multiplier in turns"),
      TS_FIELD(Scenario, "gpr.scans_per_m", kDouble, gpr.scans_per_m, Between(1.0, 5000.0), "1/m",
               "scans per metre of encoder distance"),
      TS_FIELD(Scenario, "gpr.samples", kInt, gpr.samples, Between(16, 16384), "",
               "samples per scan"),
      TS_FIELD(Scenario, "gpr.range_ns", kDouble, gpr.range_ns, LeftOpen(0.0, 1000.0), "ns",
               "two-way time window"),
      TS_FIELD(Scenario, "gpr.center_freq_ghz", kDouble, gpr.center_freq_ghz, LeftOpen(0.0, 10.0),
               "GHz", "antenna centre frequency"),
      TS_FIELD(Scenario, "gpr.noise_sigma", kDouble, gpr.noise_sigma, Between(0.0, 0.5), "",
               "noise relative to full scale"),
      TS_FIELD(Scenario, "gpr.antenna_height_m", kDouble, gpr.antenna_height_m, Between(0.0, 0.5),
               "m", "air gap between antenna and deck"),
      TS_FIELD(Scenario, "gpr.tx_rx_offset_m", kDouble, gpr.tx_rx_offset_m, Between(0.0, 0.5),
               "m", "transmitter-receiver spacing along the direction of travel"),
      TS_FIELD(Scenario, "gpr.time_zero_ns", kDouble, gpr.time_zero_ns, NonNegative(), "ns",
               "time of the direct wave in the window"),
      TS_FIELD(Scenario, "gpr.bits", kInt, gpr.bits, Between(8, 32), "",
               "DZT sample depth: 8, 16 or 32"),
      TS_FIELD(Scenario, "gpr.ringing", kDouble, gpr.ringing, Between(0.0, 1.0), "",
               "antenna ringing after the direct wave, relative to it"),
      TS_FIELD(Scenario, "gpr.clutter", kDouble, gpr.clutter, Between(0.0, 2.0), "",
               "scattering from aggregate and voids in the slab, relative to a bar's echo"),
      TS_FIELD(Scenario, "rig.calib_error_m", kDouble, rig.calib_error_m, Between(0.0, 0.5), "m",
               "sd of the calibrated T_cam_from_gpr translation, per axis"),
      TS_FIELD(Scenario, "rig.calib_error_deg", kDouble, rig.calib_error_deg, Between(0.0, 20.0),
               "deg", "sd of its rotation, per axis"),
      TS_FIELD(Scenario, "rig.gpr_offset_x_m", kDouble, rig.gpr_offset_x_m, Between(-1.0, 1.0), "m",
               "GPR origin ahead of the camera's nadir"),
      TS_FIELD(Scenario, "rig.gpr_offset_y_m", kDouble, rig.gpr_offset_y_m, Between(-1.0, 1.0), "m",
               "GPR origin left of the camera's nadir"),
  };
  return fields;
}

const std::vector<Field<LandmarkConfig>>& LandmarkFields() {
  static const std::vector<Field<LandmarkConfig>> fields = {
      TS_FIELD(LandmarkConfig, "x_m", kDouble, x_m, Any(), "m", "plate centre x (deck frame)"),
      TS_FIELD(LandmarkConfig, "y_m", kDouble, y_m, Any(), "m", "plate centre y (deck frame)"),
      TS_FIELD(LandmarkConfig, "yaw_deg", kDouble, yaw_deg, Between(-180.0, 180.0), "deg",
               "0: the plate's length runs along x"),
      TS_FIELD(LandmarkConfig, "length_m", kDouble, length_m, Between(0.05, 3.0), "m",
               "plate side along its own x"),
      TS_FIELD(LandmarkConfig, "width_m", kDouble, width_m, Between(0.05, 3.0), "m",
               "plate side across"),
      TS_FIELD(LandmarkConfig, "thickness_m", kDouble, thickness_m, Between(0.001, 0.05), "m",
               "plate thickness (optional)"),
  };
  return fields;
}
#undef TS_FIELD

// Letters, digits, _ and . only: what a key or a metric.stat name may hold.
bool IsKeyName(const std::string& name) {
  return !name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                 "0123456789_.") == std::string::npos;
}

std::string ChoiceList(const std::string& key) {
  std::string out;
  for (const std::string& c : ChoicesOf(key)) out += (out.empty() ? "" : ", ") + c;
  return out;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> AllKeys() {
  std::vector<std::string> keys;
  for (const auto& f : ScenarioFields()) keys.push_back(f.key);
  keys.push_back("landmarks");
  for (const auto& f : LandmarkFields()) keys.push_back("landmarks.N." + f.key);
  return keys;
}

std::string Suggest(const std::string& key) {
  std::string best;
  size_t best_d = 4;
  for (const std::string& k : AllKeys()) {
    const size_t d = EditDistance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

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
    if (!node.IsMap()) return Status::Error(Where(node, prefix) + ": expected a map of fusion keys");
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
      const std::string key = prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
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
      if (const YAML::Node whole = root[field.key]; whole && field.key.find('.') != std::string::npos) {
        if (present) return Status::Error(Where(whole, field.key) + ": set twice (dotted and nested)");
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
    std::stable_partition(
        s.fusion.settings.begin(), s.fusion.settings.end(),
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

std::string FormatValue(Type type, const void* member) {
  switch (type) {
    case Type::kBool:
      return *static_cast<const bool*>(member) ? "true" : "false";
    case Type::kInt:
      return std::to_string(*static_cast<const int*>(member));
    case Type::kUint64:
      return std::to_string(*static_cast<const std::uint64_t*>(member));
    case Type::kDouble:
      return core::FormatDouble(*static_cast<const double*>(member));
    case Type::kChoice:
      return *static_cast<const std::string*>(member);
  }
  return "";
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

std::string FormatScenario(const Scenario& scenario) {
  Scenario s = scenario;
  core::NestedYamlWriter yaml("# resolved scenario '" + s.name +
                              "': every key, defaults included\n");
  bool landmarks_done = false;
  for (const auto& field : ScenarioFields()) {
    // The plates come before the trajectory, as in the shipped files.
    if (!landmarks_done && field.key.rfind("trajectory.", 0) == 0) {
      std::string plates = "landmarks:\n";
      for (LandmarkConfig& lm : s.landmarks) {
        plates += "  - {";
        bool first = true;
        for (const auto& f : LandmarkFields()) {
          plates += (first ? "" : ", ") + f.key + ": " + FormatValue(f.type, f.member(lm));
          first = false;
        }
        plates += "}\n";
      }
      for (const auto& shared : ScenarioFields()) {
        if (shared.key.rfind("landmarks.", 0) == 0)
          plates += shared.key + ": " + FormatValue(shared.type, shared.member(s)) + "\n";
      }
      yaml.AddTopLevel(plates);
      landmarks_done = true;
    }
    if (field.key.rfind("landmarks.", 0) == 0) continue;
    yaml.Add(field.key, FormatValue(field.type, field.member(s)));
  }
  std::string out = yaml.text();
  if (!s.fusion.settings.empty()) out += "fusion:\n";
  for (const FusionSetting& f : s.fusion.settings) {
    YAML::Emitter value;
    value << f.value;
    out += "  " + f.key + ": " + value.c_str() + "\n";
  }
  if (!s.gates.empty()) out += "gates:\n";
  for (const GateSpec& g : s.gates) {
    out += "  " + g.metric + ": {";
    if (g.min) out += "min: " + core::FormatDouble(*g.min) + (g.max ? ", " : "");
    if (g.max) out += "max: " + core::FormatDouble(*g.max);
    out += "}\n";
  }
  return out;
}

std::vector<KeyDoc> ScenarioKeyDocs() {
  std::vector<KeyDoc> docs;
  const Scenario defaults;
  Scenario s = defaults;
  const auto type_name = [](Type t) {
    return t == Type::kBool     ? "bool"
           : t == Type::kInt    ? "int"
           : t == Type::kUint64 ? "uint"
           : t == Type::kChoice ? "choice"
                                : "number";
  };
  for (const auto& f : ScenarioFields()) {
    docs.push_back(
        {f.key, type_name(f.type), FormatValue(f.type, f.member(s)), f.unit,
         f.doc + (f.type == Type::kChoice                          ? "; one of " + ChoiceList(f.key)
                  : f.range.lo == -kInf && f.range.hi == kInf ? ""
                                                               : "; " + f.range.Describe())});
  }
  LandmarkConfig lm;
  for (const auto& f : LandmarkFields()) {
    docs.push_back(
        {"landmarks[].", type_name(f.type), FormatValue(f.type, f.member(lm)), f.unit, f.doc});
    docs.back().key += f.key;
  }
  return docs;
}

}  // namespace trisense::sim
