#include "sim/scenario/scenario_keys.h"

#include <yaml-cpp/yaml.h>

#include <map>

#include "core/io/csv.h"
#include "core/io/yaml_util.h"

namespace trisense::sim::scenario_keys {

std::string Range::Describe() const {
  const auto num = [](double v) { return core::FormatDouble(v); };
  if (hi == kInf) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (lo == -kInf) return std::string(hi_open ? "< " : "<= ") + num(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
         (hi_open ? ")" : "]");
}

const std::vector<std::string>& ChoicesOf(const std::string& key) {
  static const std::map<std::string, std::vector<std::string>> choices = {
      {"deck.finish", {"broom", "tined", "smooth"}}};
  static const std::vector<std::string> none;
  const auto it = choices.find(key);
  return it == choices.end() ? none : it->second;
}

std::string ChoiceList(const std::string& key) {
  std::string out;
  for (const std::string& c : ChoicesOf(key)) out += (out.empty() ? "" : ", ") + c;
  return out;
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

namespace {

Range Positive() { return {0.0, kInf, true, false}; }
Range NonNegative() { return {0.0, kInf, false, false}; }
Range Between(double lo, double hi) { return {lo, hi, false, false}; }
Range Any() { return {}; }
// (lo, hi]
Range LeftOpen(double lo, double hi) { return {lo, hi, true, false}; }
// [lo, hi)
Range RightOpen(double lo, double hi) { return {lo, hi, false, true}; }

}  // namespace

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
      TS_FIELD(Scenario, "deck.cross_slope", kDouble, deck.cross_slope, Between(0.0, 0.1), "",
               "crown: the surface falls by this slope on each side of deck.crown_y_m "
               "(decks: 0.015-0.02)"),
      TS_FIELD(Scenario, "deck.crown_y_m", kDouble, deck.crown_y_m, Between(-50.0, 50.0), "m",
               "y of the crown line"),
      TS_FIELD(Scenario, "deck.grade", kDouble, deck.grade, Between(-0.1, 0.1), "",
               "longitudinal grade: rise per metre along x"),
      TS_FIELD(Scenario, "deck.vertical_curve_m", kDouble, deck.vertical_curve_m,
               Between(-1e6, 1e6), "m",
               "radius of a vertical curve centred on the deck: > 0 crest, < 0 sag, 0 none "
               "(at least 50 m either way)"),
      TS_FIELD(Scenario, "deck.joint_step_m", kDouble, deck.joint_step_m, Between(0.0, 0.02), "m",
               "sd of the height step at each transverse joint (deck.texture.joint_spacing_m)"),
      TS_FIELD(Scenario, "deck.joint_gap_m", kDouble, deck.joint_gap_m, Between(0.0, 0.05), "m",
               "width of a transverse joint's open gap"),
      TS_FIELD(Scenario, "deck.conductivity_s_per_m", kDouble, deck.conductivity_s_per_m,
               Between(0.0, 1.0), "S/m", "concrete conductivity (GPR attenuation)"),
      TS_FIELD(Scenario, "deck.eps_r_sigma", kDouble, deck.eps_r_sigma, Between(0.0, 0.3), "",
               "relative sd of eps_r along the deck, correlated over about 1 m"),
      TS_FIELD(Scenario, "deck.finish", kChoice, deck.finish, Any(), "",
               "surface finish: broom (aggregate and grit), tined (transverse grooves 9.5-28.5 "
               "mm apart), smooth (trowelled: faint texture)"),
      TS_FIELD(Scenario, "deck.texture_contrast", kDouble, deck.texture_contrast, Between(0.0, 3.0),
               "", "contrast of the aggregate and grit (1: the shipped texture)"),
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
               Between(0, 200), "", "cracks on the deck: meandering, branching, 3-9 mm wide"),
      TS_FIELD(Scenario, "deck.texture.joint_spacing_m", kDouble, deck.texture.joint_spacing_m,
               NonNegative(), "m", "transverse joints every this many metres (0: none)"),
      TS_FIELD(Scenario, "deck.texture.stain_contrast", kDouble, deck.texture.stain_contrast,
               Between(0.0, 0.5), "", "relative brightness swing of large stains"),
      TS_FIELD(Scenario, "deck.texture.wet_fraction", kDouble, deck.texture.wet_fraction,
               Between(0.0, 0.8), "", "share of the deck darkened by wet spots"),
      TS_FIELD(Scenario, "deck.texture.patch_count", kInt, deck.texture.patch_count,
               Between(0, 100), "", "repair patches: smooth, lighter rectangles"),
      TS_FIELD(Scenario, "deck.texture.oil_spot_count", kInt, deck.texture.oil_spot_count,
               Between(0, 1000), "", "oil spots and dark blotches: ragged dark discs of 4-25 cm"),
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
      TS_FIELD(Scenario, "camera.calib_error_k1", kDouble, camera.calib_error_k1, Between(0.0, 0.5),
               "", "sd of k1 in calib.yaml against the rendering camera"),
      TS_FIELD(Scenario, "camera.calib_error_k2", kDouble, camera.calib_error_k2, Between(0.0, 0.5),
               "", "sd of k2 in calib.yaml against the rendering camera"),
      TS_FIELD(Scenario, "camera.calib_error_p1", kDouble, camera.calib_error_p1,
               Between(0.0, 0.05), "", "sd of p1 in calib.yaml against the rendering camera"),
      TS_FIELD(Scenario, "camera.calib_error_p2", kDouble, camera.calib_error_p2,
               Between(0.0, 0.05), "", "sd of p2 in calib.yaml against the rendering camera"),
      TS_FIELD(Scenario, "camera.gain_jitter", kDouble, camera.gain_jitter, Between(0.0, 0.5), "",
               "sd of the frame-to-frame gain (auto exposure), relative"),
      TS_FIELD(Scenario, "camera.vignetting", kDouble, camera.vignetting, Between(0.0, 0.9), "",
               "brightness lost at the image corners, relative (1 - v (r / r_corner)^2)"),
      TS_FIELD(Scenario, "camera.exposure_s", kDouble, camera.exposure_s, Between(0.0, 0.2), "s",
               "exposure time: motion blur from the cart's motion during it"),
      TS_FIELD(Scenario, "camera.rolling_shutter_s", kDouble, camera.rolling_shutter_s,
               Between(0.0, 0.2), "s",
               "rolling shutter: time from the first row's exposure to the last's (0: global)"),
      TS_FIELD(Scenario, "camera.jpeg_quality", kInt, camera.jpeg_quality, Between(0, 100), "",
               "0: PNG images; 1-100: the camera's JPEG compression at this quality"),
      TS_FIELD(Scenario, "camera.defocus_px", kDouble, camera.defocus_px, Between(0.0, 10.0), "px",
               "defocus blur: sd of its Gaussian, pixels"),
      TS_FIELD(Scenario, "camera.blind_start_s", kDouble, camera.blind_start_s, NonNegative(), "s",
               "the camera is blinded (over-exposed: the sun in the lens) from this time"),
      TS_FIELD(Scenario, "camera.blind_duration_s", kDouble, camera.blind_duration_s, NonNegative(),
               "s", "for this long (0: never)"),
      TS_FIELD(Scenario, "encoder.pulses_per_m", kDouble, encoder.pulses_per_m, Between(10.0, 1e6),
               "1/m", "encoder resolution"),
      TS_FIELD(Scenario, "encoder.scale_error", kDouble, encoder.scale_error, Between(-0.2, 0.2),
               "", "relative error of the wheel calibration"),
      TS_FIELD(Scenario, "encoder.scale_sigma", kDouble, encoder.scale_sigma, Between(0.0, 0.2), "",
               "1 sigma of the wheel's calibration as the crew knows it (rig.yaml)"),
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
      TS_FIELD(Scenario, "gpr.tx_rx_offset_m", kDouble, gpr.tx_rx_offset_m, Between(0.0, 0.5), "m",
               "transmitter-receiver spacing along the direction of travel"),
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

}  // namespace trisense::sim::scenario_keys

namespace trisense::sim {

using scenario_keys::ChoiceList;
using scenario_keys::FormatValue;
using scenario_keys::kInf;
using scenario_keys::LandmarkFields;
using scenario_keys::ScenarioFields;
using scenario_keys::Type;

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
         f.doc + (f.type == Type::kChoice                     ? "; one of " + ChoiceList(f.key)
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
