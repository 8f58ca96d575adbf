#include "sim/world/world.h"

#include <algorithm>
#include <cmath>

#include "sim/random/rng.h"
#include "sim/world/value_noise.h"

namespace trisense::sim {

bool Plate::Contains(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d uv = ToPlate(xy);
  return std::abs(uv.x()) <= 0.5 * length_m && std::abs(uv.y()) <= 0.5 * width_m;
}

std::array<Eigen::Vector3d, 4> Plate::TopCorners() const {
  const double c = cos_yaw;
  const double s = sin_yaw;
  const double hu = 0.5 * length_m;
  const double hv = 0.5 * width_m;
  const std::array<Eigen::Vector2d, 4> uv = {Eigen::Vector2d(-hu, -hv), Eigen::Vector2d(hu, -hv),
                                             Eigen::Vector2d(hu, hv), Eigen::Vector2d(-hu, hv)};
  std::array<Eigen::Vector3d, 4> out;
  for (int i = 0; i < 4; ++i) {
    out[i] = Eigen::Vector3d(center_m.x() + c * uv[i].x() - s * uv[i].y(),
                             center_m.y() + s * uv[i].x() + c * uv[i].y(), thickness_m);
  }
  return out;
}

float SrgbToLinear(int value) {
  const float c = static_cast<float>(value) / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float LinearToSrgb(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return 255.0f * (c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f);
}

namespace {

// Worn paint: the red fades towards a dusty pink, the black towards grey
// (linear light), by up to this share at landmarks.wear = 1.
constexpr Rgb kFadedRed = {0.40f, 0.20f, 0.18f};
constexpr Rgb kGreyedBlack = {0.10f, 0.10f, 0.09f};
constexpr float kMaxFade = 0.6f;
// Dirt: concrete dust in spots of 2 cm noise cells, covering up to a third
// of the top at wear 1.
constexpr Rgb kDirt = {0.17f, 0.16f, 0.14f};
constexpr float kDirtInvCell = 1.0f / 0.02f;
// eps_r along the deck: cosines of wavelengths 1-5 m (correlated over about a metre).
constexpr int kEpsWaves = 8;
// Clutter: scatterers per square metre of deck, in the slab.
constexpr double kScatterersPerM2 = 40.0;

Rgb Mix(const Rgb& a, const Rgb& b, float t) {
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

}  // namespace

World::World(const Scenario& scenario)
    : deck_(scenario.deck),
      texture_(scenario.deck, scenario.seed),
      lighting_(scenario.lighting),
      plate_finish_(scenario.plate_finish) {
  for (size_t i = 0; i < scenario.landmarks.size(); ++i) {
    const LandmarkConfig& lm = scenario.landmarks[i];
    Plate p;
    p.id = static_cast<int>(i);
    p.center_m = {lm.x_m, lm.y_m};
    p.yaw_rad = lm.yaw_deg * M_PI / 180.0;
    p.cos_yaw = std::cos(p.yaw_rad);
    p.sin_yaw = std::sin(p.yaw_rad);
    p.length_m = lm.length_m;
    p.width_m = lm.width_m;
    p.thickness_m = lm.thickness_m;
    plates_.push_back(p);
  }
  for (const Plate& p : plates_) {
    bool known = false;
    for (const core::PlateType& t : catalogue_.plate_types) {
      known = known ||
              (std::abs(t.length_m - p.length_m) < 1e-9 && std::abs(t.width_m - p.width_m) < 1e-9);
    }
    if (!known) catalogue_.plate_types.push_back({p.length_m, p.width_m});
  }
  for (int k = 0; k < 2; ++k) {
    const auto& c = catalogue_.top_colors_rgb[k];
    top_linear_[k] = {SrgbToLinear(c[0]), SrgbToLinear(c[1]), SrgbToLinear(c[2])};
  }
  const auto fade = static_cast<float>(kMaxFade * plate_finish_.wear);
  top_linear_[0] = Mix(top_linear_[0], kGreyedBlack, fade);
  top_linear_[1] = Mix(top_linear_[1], kFadedRed, fade);
  dirt_key_ = static_cast<std::uint32_t>(
      Mix64(HashKey(scenario.seed, 3, static_cast<std::uint64_t>(Stream::kTexture))) >> 32);

  // Two rebar mats; in each, transverse bars (along y) lie on the longitudinal ones.
  Rng rng(scenario.seed, 0, Stream::kRebar);
  const RebarConfig& r = deck_.rebar;
  const double top_transverse = r.top_cover_m;
  const double top_longitudinal = r.top_cover_m + r.diameter_m;
  const double bottom_longitudinal = deck_.slab_thickness_m - r.bottom_cover_m - r.diameter_m;
  const double bottom_transverse = bottom_longitudinal - r.diameter_m;
  const double phase_x = rng.Uniform(0.0, r.spacing_m);
  const double phase_y = rng.Uniform(0.0, r.spacing_m);
  for (double depth : {top_transverse, bottom_transverse}) {
    for (double x = phase_x; x < deck_.length_m; x += r.spacing_m) {
      rebar_.push_back({false, x + rng.Normal(0.0, r.jitter_m), depth, r.diameter_m});
    }
  }
  for (double depth : {top_longitudinal, bottom_longitudinal}) {
    for (double y = -0.5 * deck_.width_m + phase_y; y < 0.5 * deck_.width_m; y += r.spacing_m) {
      rebar_.push_back({true, y + rng.Normal(0.0, r.jitter_m), depth, r.diameter_m});
    }
  }

  if (deck_.eps_r_sigma > 0.0) {
    Rng eps_rng(scenario.seed, 0, Stream::kPermittivity);
    for (int i = 0; i < kEpsWaves; ++i)
      eps_waves_.push_back({eps_rng.Uniform(1.0, 5.0), eps_rng.Uniform(0.0, 2.0 * M_PI)});
  }
  if (scenario.gpr.clutter > 0.0) {
    Rng clutter_rng(scenario.seed, 0, Stream::kClutter);
    const auto count =
        static_cast<int>(std::lround(kScatterersPerM2 * deck_.length_m * deck_.width_m));
    for (int i = 0; i < count; ++i) {
      Scatterer sc;
      sc.xy_m = {clutter_rng.Uniform(0.0, deck_.length_m),
                 clutter_rng.Uniform(-0.5 * deck_.width_m, 0.5 * deck_.width_m)};
      sc.depth_m = clutter_rng.Uniform(0.01, deck_.slab_thickness_m - 0.01);
      sc.strength = scenario.gpr.clutter * clutter_rng.Normal(0.0, 1.0);
      scatterers_.push_back(sc);
    }
    std::sort(scatterers_.begin(), scatterers_.end(),
              [](const Scatterer& a, const Scatterer& b) { return a.xy_m.x() < b.xy_m.x(); });
  }
}

double World::EpsR(double x) const {
  if (eps_waves_.empty()) return deck_.eps_r;
  double g = 0.0;
  for (const auto& [wavelength, phase] : eps_waves_)
    g += std::cos(2.0 * M_PI * x / wavelength + phase);
  g *= std::sqrt(2.0 / kEpsWaves);
  return std::max(1.0, deck_.eps_r * (1.0 + deck_.eps_r_sigma * g));
}

World::World(const Scenario& scenario, std::vector<RebarBar> rebar) : World(scenario) {
  rebar_ = std::move(rebar);
}

Rgb World::PlateTopAlbedo(const Plate& plate, double u, double v) const {
  const double cell = catalogue_.checker_cell_m;
  const auto i = static_cast<long>(std::floor((u + 0.5 * plate.length_m) / cell));
  const auto j = static_cast<long>(std::floor((v + 0.5 * plate.width_m) / cell));
  const double du = u + 0.5 * plate.length_m - (static_cast<double>(i) + 0.5) * cell;
  const double dv = v + 0.5 * plate.width_m - (static_cast<double>(j) + 0.5) * cell;
  const double r = 0.5 * catalogue_.dot_diameter_m;
  const bool dot = std::abs(du) < r && std::abs(dv) < r;
  const Rgb& paint = top_linear_[((i + j) & 1) ^ (dot ? 1 : 0)];
  if (plate_finish_.wear <= 0.0) return paint;
  // Each plate its own dirt: the noise is offset by the plate's id.
  const float noise = ValueNoise(static_cast<float>(u + 7.3 * plate.id),
                                 static_cast<float>(v), kDirtInvCell, dirt_key_);
  const float threshold = 1.0f - 0.35f * static_cast<float>(plate_finish_.wear);
  const float dirt = std::clamp((noise - threshold) / 0.05f, 0.0f, 1.0f);
  return Mix(paint, kDirt, 0.8f * dirt);
}

}  // namespace trisense::sim
