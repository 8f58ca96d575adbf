#pragma once
// A scenario: everything the simulator needs to build one survey, plus the
// fusion switches a study varies. Parsed in one place (LoadScenario) from
// YAML with `--set key=value` overrides; unknown keys, wrong types and
// out-of-range values are errors naming the file, line and key.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/io/status.h"

namespace trisense::sim {

struct RebarConfig {
  double top_cover_m = 0.05;     // depth of the top of the top mat's bars below the deck surface
  double bottom_cover_m = 0.04;  // distance from the slab bottom up to the bottom mat's bars
  double spacing_m = 0.2;        // centre-to-centre spacing of the bars in each direction
  double diameter_m = 0.016;     // bar diameter
  double jitter_m = 0.01;        // placement tolerance (standard deviation)
};

struct TextureConfig {
  int crack_count = 6;           // cracks drawn on the deck (meandering, branching)
  double joint_spacing_m = 0.0;  // transverse joints every this many metres (0: none)
  double stain_contrast = 0.15;  // relative brightness swing of large stains
  double wet_fraction = 0.0;     // share of the deck darkened by wet spots
  int patch_count = 0;           // repair patches (smooth, lighter rectangles)
  int oil_spot_count = 0;        // oil spots and dark blotches
};

struct DeckConfig {
  double length_m = 10.0;              // along x
  double width_m = 3.6;                // across (y from -width/2 to +width/2)
  double eps_r = 7.0;                  // relative permittivity of the concrete
  double slab_thickness_m = 0.2;       // slab bottom depth
  double conductivity_s_per_m = 0.01;  // concrete conductivity (GPR attenuation)
  double eps_r_sigma = 0.0;            // relative sd of eps_r along the deck (correlated over ~1 m)
  std::string finish = "broom";        // surface finish: broom, tined or smooth
  double texture_contrast = 1.0;  // contrast of the aggregate and grit (1: the shipped texture)
  // Its shape (sim/surface/deck_surface.h): all 0 is the plane z = 0.
  double cross_slope = 0.0;       // crown: the surface falls by this slope each side of crown_y_m
  double crown_y_m = 0.0;         // y of the crown line
  double grade = 0.0;             // rise per metre along x
  double vertical_curve_m = 0.0;  // radius of a vertical curve centred on the deck (> 0 crest,
                                  // < 0 sag; 0: none)
  double joint_step_m = 0.0;      // sd of the height step at each transverse joint
  double joint_gap_m = 0.012;     // width of a transverse joint's open gap
  RebarConfig rebar;
  TextureConfig texture;
};

struct LandmarkConfig {
  double x_m = 0.0;  // centre of the plate, deck frame
  double y_m = 0.0;
  double yaw_deg = 0.0;  // 0: the plate's length runs along the deck's x
  double length_m = 0.6;
  double width_m = 0.3;
  double thickness_m = 0.006;
};

// What every plate's top shares: its paint's wear and its gloss.
struct PlateFinishConfig {
  double wear = 0.0;   // 0: new paint; 1: faded red, greyed black, dirt spots
  double glare = 0.0;  // specular reflection of the sun off the painted top
};

// The sun and the cart's shadow on the deck.
struct LightingConfig {
  double sun_elevation_deg = 60.0;
  double sun_azimuth_deg = 150.0;  // direction towards the sun, deck frame, from +x to +y
  double cart_shadow = 0.0;        // share of the light the cart's shadow takes away
};

struct TrajectoryConfig {
  int passes = 3;                    // straight passes, joined by U-turns
  double speed_mps = 0.4;            // mean pushing speed on the straights
  double start_x_m = 0.5;            // where the first pass starts (GPR origin)
  double end_x_m = 9.5;              // where the passes turn
  double line_y_m = 0.0;             // lateral position of the first pass
  double pass_spacing_m = 0.08;      // lateral shift from one pass to the next
  double turn_radius_m = 0.6;        // radius of the U-turn arcs
  double turn_speed_factor = 0.6;    // speed in turns relative to speed_mps
  double speed_jitter = 0.08;        // relative standard deviation of the speed
  double lateral_wander_m = 0.03;    // rms lateral wander of the hand-pushed cart
  double wander_wavelength_m = 2.0;  // typical wavelength of the wander
  double tilt_jitter_deg = 0.3;      // rms roll/pitch of the cart body
};

struct CameraConfig {
  int width_px = 640;
  int height_px = 480;
  double hfov_deg = 60.0;    // horizontal field of view
  double fps = 5.0;          // frame rate of the camera clock
  double height_m = 1.2;     // camera centre above the deck
  double pitch_deg = 0.0;    // forward tilt of the optical axis from straight down
  double noise_sigma = 2.0;  // sensor noise, 8-bit digital numbers
  double k1 = -0.05;         // radial-tangential distortion (OpenCV order)
  double k2 = 0.01;
  double p1 = 0.0;
  double p2 = 0.0;
  int supersampling = 2;            // samples per pixel along each axis
  double dropped_frame_rate = 0.0;  // probability that a frame is lost
  double timestamp_jitter_s = 0.0;  // standard deviation of the frame timestamps
  double calib_error_px = 0.0;      // sd of fx, fy, cx, cy in calib.yaml against the true camera
  double calib_error_k1 = 0.0;      // sd of k1 there
  double calib_error_k2 = 0.0;      // sd of k2 there
  double calib_error_p1 = 0.0;      // sd of p1 there
  double calib_error_p2 = 0.0;      // sd of p2 there
  double gain_jitter = 0.0;         // sd of the frame-to-frame gain (relative)
  double vignetting = 0.0;          // brightness lost at the image corners (relative)
  double exposure_s = 0.0;          // exposure time: motion blur from the cart's motion
  double rolling_shutter_s = 0.0;   // readout time of a frame, first row to last (0: global)
  int jpeg_quality = 0;             // 0: PNG images; 1-100: JPEG at this quality
  double defocus_px = 0.0;          // sd of the defocus blur, pixels (0: sharp)
  double blind_start_s = 0.0;       // the camera is blinded (over-exposed) from this time ...
  double blind_duration_s = 0.0;    // ... for this long (0: never)
};

struct EncoderConfig {
  double pulses_per_m = 1785.0;   // encoder resolution
  double scale_error = 0.0;       // relative error of the wheel's calibration
  double scale_sigma = 0.005;     // its 1 sigma as the crew knows it (rig.yaml)
  double slip_rate_per_m = 0.0;   // slip/skid events per metre on straights
  double slip_max_m = 0.01;       // largest slip (under- or over-count)
  double turn_slip_factor = 4.0;  // slip rate multiplier in turns
};

struct GprConfig {
  double scans_per_m = 390.0;      // scans triggered per metre of encoder distance
  int samples = 1024;              // samples per scan
  double range_ns = 8.0;           // two-way time window
  double center_freq_ghz = 1.6;    // antenna centre frequency (Ricker wavelet)
  double noise_sigma = 0.003;      // noise relative to full scale
  double antenna_height_m = 0.02;  // air gap between antenna and deck
  double tx_rx_offset_m = 0.03;    // transmitter-receiver spacing along the direction of travel
  double time_zero_ns = 0.8;       // time of the direct wave within the window
  int bits = 16;                   // sample depth of the DZT (8, 16 or 32)
  double ringing = 0.0;            // antenna ringing, relative to the direct wave
  double clutter = 0.0;            // scattering from aggregate and voids, relative to a rebar
};

struct RigConfig {
  double calib_error_m = 0.0;  // error of the calibrated T_cam_from_gpr translation (per axis, sd)
  double calib_error_deg = 0.0;  // error of its rotation (per axis, sd)
  double gpr_offset_x_m = 0.03;  // GPR origin ahead of the camera's nadir
  double gpr_offset_y_m = 0.0;   // GPR origin left of the camera's nadir
};

// The `fusion:` block: the fusion keys a scenario sets, carried as given.
// sim runs no fusion code; eval applies them to the core's fusion options,
// which check them (`trisense keys` lists them as fusion.KEY).
struct FusionSetting {
  std::string key;    // below `fusion.`: "optimize.beta_max"
  std::string value;  // YAML text
  std::string where;  // "file:line: fusion.KEY" or "--set fusion.KEY=v: fusion.KEY"
};
struct FusionConfig {
  std::vector<FusionSetting> settings;  // in order; a --set comes after the file's keys
};

// A bound of the `gates:` block: `e_tri_pct.p95: {max: 0.9}` bounds a study
// summary's statistic (`trisense gate` reads them; sim only carries them).
struct GateSpec {
  std::string metric;  // "metric.stat" or "success_rate"
  std::optional<double> min, max;
};

struct Scenario {
  std::uint64_t seed = 1;
  std::string name;  // file stem, or "paper_bridge" for the built-in default
  DeckConfig deck;
  std::vector<LandmarkConfig> landmarks;
  PlateFinishConfig plate_finish;  // keys landmarks.wear, landmarks.glare
  LightingConfig lighting;
  TrajectoryConfig trajectory;
  CameraConfig camera;
  EncoderConfig encoder;
  GprConfig gpr;
  RigConfig rig;
  FusionConfig fusion;
  std::vector<GateSpec> gates;  // accuracy gates of studies of this scenario
};

// A `--set key=value` override.
struct Override {
  std::string key;
  std::string value;  // YAML text
};
// Parses "key=value"; the error names the argument.
core::Expected<Override> ParseOverride(const std::string& argument);

// A seed given on the command line (--seed, --first-seed): the one seed rule,
// an integer in [0, 2^63); the error names `option`.
core::Expected<std::uint64_t> ParseSeed(const std::string& text, const std::string& option);

// Loads a scenario file, or the built-in paper_bridge when `path` is empty,
// then applies the overrides in order and checks the result.
core::Expected<Scenario> LoadScenario(const std::string& path,
                                      const std::vector<Override>& overrides);
// Loads a scenario from YAML text; `origin` names it in messages.
core::Expected<Scenario> LoadScenarioText(const std::string& text, const std::string& origin,
                                          const std::vector<Override>& overrides);

// The same survey in the idealised world: every field-like nuisance key
// (scenarios/README.md, "Field-like nuisance") back at its default, off:
// exact calibration and timing, a global shutter, no blur, defocus, JPEG,
// gain change, vignetting or shadow, no wet spots, patches or oil spots, new
// plates, a flat deck, no GPR ringing, clutter or permittivity drift.
// scenarios/ideal.yaml is Idealised(paper_bridge.yaml).
Scenario Idealised(Scenario scenario);

// The fully resolved scenario as YAML that LoadScenarioText reads back unchanged.
std::string FormatScenario(const Scenario& scenario);

// One line per key: "key | type | default | unit | description", for docs and tests.
struct KeyDoc {
  std::string key, type, default_value, unit, description;
};
std::vector<KeyDoc> ScenarioKeyDocs();

// The built-in default scenario (scenarios/paper_bridge.yaml, compiled in).
const std::string& BuiltinScenarioText();

}  // namespace trisense::sim
