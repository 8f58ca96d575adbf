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
  const double hu = 0.5 * length_m;
  const double hv = 0.5 * width_m;
  return {ToDeck(-hu, -hv, thickness_m), ToDeck(hu, -hv, thickness_m), ToDeck(hu, hv, thickness_m),
          ToDeck(-hu, hv, thickness_m)};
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

// A plate at rest on the deck's tangent plane under its centre, its length
// along its yaw.
Plate RestingPlate(const LandmarkConfig& lm, int id, const DeckSurface& surface) {
  Plate p;
  p.id = id;
  p.center_m = {lm.x_m, lm.y_m};
  p.yaw_rad = lm.yaw_deg * M_PI / 180.0;
  p.cos_yaw = std::cos(p.yaw_rad);
  p.sin_yaw = std::sin(p.yaw_rad);
  p.length_m = lm.length_m;
  p.width_m = lm.width_m;
  p.thickness_m = lm.thickness_m;
  const Eigen::Vector3d w = surface.Normal(lm.x_m, lm.y_m);
  const Eigen::Vector3d along(p.cos_yaw, p.sin_yaw, 0.0);
  const Eigen::Vector3d u = (along - along.dot(w) * w).normalized();
  p.deck_from_plate.col(0) = u;
  p.deck_from_plate.col(1) = w.cross(u);
  p.deck_from_plate.col(2) = w;
  p.base_m = Eigen::Vector3d(lm.x_m, lm.y_m, surface.Height(lm.x_m, lm.y_m));
  return p;
}

// Two rebar mats; in each, transverse bars (along y) lie on the longitudinal ones.
std::vector<RebarBar> RebarMats(const DeckConfig& deck, std::uint64_t seed) {
  std::vector<RebarBar> bars;
  Rng rng(seed, 0, Stream::kRebar);
  const RebarConfig& r = deck.rebar;
  const double top_transverse = r.top_cover_m;
  const double top_longitudinal = r.top_cover_m + r.diameter_m;
  const double bottom_longitudinal = deck.slab_thickness_m - r.bottom_cover_m - r.diameter_m;
  const double bottom_transverse = bottom_longitudinal - r.diameter_m;
  const double phase_x = rng.Uniform(0.0, r.spacing_m);
  const double phase_y = rng.Uniform(0.0, r.spacing_m);
  for (double depth : {top_transverse, bottom_transverse}) {
    for (double x = phase_x; x < deck.length_m; x += r.spacing_m) {
      bars.push_back({false, x + rng.Normal(0.0, r.jitter_m), depth, r.diameter_m});
    }
  }
  for (double depth : {top_longitudinal, bottom_longitudinal}) {
    for (double y = -0.5 * deck.width_m + phase_y; y < 0.5 * deck.width_m; y += r.spacing_m) {
      bars.push_back({true, y + rng.Normal(0.0, r.jitter_m), depth, r.diameter_m});
    }
  }
  return bars;
}

// The clutter's point scatterers in the slab (kScatterersPerM2), sorted by x.
std::vector<Scatterer> Scatterers(const DeckConfig& deck, double clutter, std::uint64_t seed) {
  std::vector<Scatterer> out;
  Rng clutter_rng(seed, 0, Stream::kClutter);
  const auto count = static_cast<int>(std::lround(kScatterersPerM2 * deck.length_m * deck.width_m));
  for (int i = 0; i < count; ++i) {
    Scatterer sc;
    sc.xy_m = {clutter_rng.Uniform(0.0, deck.length_m),
               clutter_rng.Uniform(-0.5 * deck.width_m, 0.5 * deck.width_m)};
    sc.depth_m = clutter_rng.Uniform(0.01, deck.slab_thickness_m - 0.01);
    sc.strength = clutter * clutter_rng.Normal(0.0, 1.0);
    out.push_back(sc);
  }
  std::sort(out.begin(), out.end(),
            [](const Scatterer& a, const Scatterer& b) { return a.xy_m.x() < b.xy_m.x(); });
  return out;
}

}  // namespace

World::World(const Scenario& scenario)
    : deck_(scenario.deck),
      surface_(scenario.deck, scenario.seed),
      texture_(scenario.deck, scenario.seed),
      lighting_(scenario.lighting),
      plate_finish_(scenario.plate_finish) {
  for (size_t i = 0; i < scenario.landmarks.size(); ++i) {
    plates_.push_back(RestingPlate(scenario.landmarks[i], static_cast<int>(i), surface_));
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

  rebar_ = RebarMats(deck_, scenario.seed);
  if (deck_.eps_r_sigma > 0.0) {
    Rng eps_rng(scenario.seed, 0, Stream::kPermittivity);
    for (int i = 0; i < kEpsWaves; ++i)
      eps_waves_.push_back({eps_rng.Uniform(1.0, 5.0), eps_rng.Uniform(0.0, 2.0 * M_PI)});
  }
  if (scenario.gpr.clutter > 0.0)
    scatterers_ = Scatterers(deck_, scenario.gpr.clutter, scenario.seed);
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

namespace {

// What a plate's top looks like: its checkerboard and dots, its paint as
// worn, its dirt; in double for the pattern, as the plate's pose is.
struct TopFinish {
  double cell, dot_radius, half_length, half_width;
  double dirt_shift_u;  // each plate its own dirt: the noise offset by the plate's id
  Rgb dark, light;      // the catalogue's two colours as worn
  std::uint32_t dirt_key;
  float dirt_threshold;
};

TopFinish FinishOf(const core::LandmarkCatalogue& catalogue, const std::array<Rgb, 2>& paint,
                   std::uint32_t dirt_key, double wear, const Plate& plate) {
  return {catalogue.checker_cell_m,
          0.5 * catalogue.dot_diameter_m,
          0.5 * plate.length_m,
          0.5 * plate.width_m,
          7.3 * plate.id,
          paint[0],
          paint[1],
          dirt_key,
          1.0f - 0.35f * static_cast<float>(wear)};
}

// The albedo at plate coordinates (u, v); kWorn: with dirt. Branch-free,
// with the floors by truncation and correction, so loops over it vectorise
// (the cells are counted in 32 bits: a plate has far fewer).
template <bool kWorn>
inline Rgb TopAlbedoAt(const TopFinish& f, double u, double v) {
  const double su = (u + f.half_length) / f.cell;
  const double sv = (v + f.half_width) / f.cell;
  auto i = static_cast<std::int32_t>(su);
  auto j = static_cast<std::int32_t>(sv);
  i -= su < static_cast<double>(i);
  j -= sv < static_cast<double>(j);
  const double du = u + f.half_length - (static_cast<double>(i) + 0.5) * f.cell;
  const double dv = v + f.half_width - (static_cast<double>(j) + 0.5) * f.cell;
  const std::int32_t dot = static_cast<std::int32_t>(std::abs(du) < f.dot_radius) &
                           static_cast<std::int32_t>(std::abs(dv) < f.dot_radius);
  const bool second = (((i + j) & 1) ^ dot) != 0;
  const Rgb paint = {second ? f.light.r : f.dark.r, second ? f.light.g : f.dark.g,
                     second ? f.light.b : f.dark.b};
  if (!kWorn) return paint;
  const float noise = ValueNoise(static_cast<float>(u + f.dirt_shift_u), static_cast<float>(v),
                                 kDirtInvCell, f.dirt_key);
  // std::clamp's value, in a form that GCC turns into selects.
  // std::clamp's value, in a form that GCC turns into selects.
  const float dirt = std::min(std::max((noise - f.dirt_threshold) / 0.05f, 0.0f), 1.0f);
  return Mix(paint, kDirt, 0.8f * dirt);
}

template <bool kWorn>
[[gnu::always_inline]] inline void TopAlbedoBatch(const TopFinish& f, const Plate& p,
                                                  const float* __restrict x,
                                                  const float* __restrict y, int n,
                                                  float* __restrict r, float* __restrict g,
                                                  float* __restrict b) {
  const double cx = p.center_m.x(), cy = p.center_m.y(), c = p.cos_yaw, s = p.sin_yaw;
  // A copy, which the stores cannot alias: its colours stay in registers.
  const TopFinish local = f;
  for (int k = 0; k < n; ++k) {
    // Plate::ToPlate, term by term.
    const double dx = static_cast<double>(x[k]) - cx;
    const double dy = static_cast<double>(y[k]) - cy;
    const Rgb a = TopAlbedoAt<kWorn>(local, c * dx + s * dy, -s * dx + c * dy);
    r[k] = a.r;
    g[k] = a.g;
    b[k] = a.b;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void TopAlbedoRow(
    const TopFinish& f, const Plate& p, const float* x, const float* y, int n, float* r, float* g,
    float* b, bool worn) {
  if (worn) {
    TopAlbedoBatch<true>(f, p, x, y, n, r, g, b);
  } else {
    TopAlbedoBatch<false>(f, p, x, y, n, r, g, b);
  }
}

}  // namespace

Rgb World::PlateTopAlbedo(const Plate& plate, double u, double v) const {
  const TopFinish f = FinishOf(catalogue_, top_linear_, dirt_key_, plate_finish_.wear, plate);
  return plate_finish_.wear > 0.0 ? TopAlbedoAt<true>(f, u, v) : TopAlbedoAt<false>(f, u, v);
}

void World::PlateTopAlbedos(const Plate& plate, const float* x, const float* y, int n, float* r,
                            float* g, float* b) const {
  TopAlbedoRow(FinishOf(catalogue_, top_linear_, dirt_key_, plate_finish_.wear, plate), plate, x, y,
               n, r, g, b, plate_finish_.wear > 0.0);
}

}  // namespace trisense::sim
