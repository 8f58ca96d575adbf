#include "sim/world/deck_texture.h"

#include <algorithm>
#include <cmath>

#include "core/io/check.h"
#include "sim/random/rng.h"
#include "sim/world/point_bounds.h"
#include "sim/world/value_noise.h"

namespace trisense::sim {

namespace {

// Octaves of the concrete's matrix: grit (3 mm cells; for a broom finish
// stretched across the deck, the bristles' striations), sand (8 mm), mortar
// (24 mm) and stains (0.45 m). The fine lattices are rotated against the deck
// axes and each other, so the texture shows no grid.
struct Octaves {
  static constexpr float kSand = 1.0f / 0.005f;
  static constexpr float kMortar = 1.0f / 0.024f;
  static constexpr float kStain = 1.0f / 0.45f;
  static constexpr float kCosA = 0.8660254f, kSinA = 0.5f;         // 30 degrees
  static constexpr float kCosB = 0.4226183f, kSinB = -0.9063078f;  // -65 degrees
};

// The octaves add up in sRGB space, so the stones have the same contrast in
// the image in bright and dark stains; converted to linear light with a
// cubic fit of the sRGB curve (error below 0.003).
inline float ToLinear(float s) {
  return s * (0.012522878f + s * (0.682171111f + s * 0.305306011f));
}

// The smooth octaves of each group of G points added to its points' fine
// ones, in linear light; G fixed, so that the loop vectorises.
template <int G>
[[gnu::always_inline]] inline void AddSmooth(const float* __restrict smooth, int groups,
                                             float* __restrict grey) {
  for (int g = 0; g < groups; ++g) {
    for (int k = 0; k < G; ++k) grey[g * G + k] = ToLinear(grey[g * G + k] + smooth[g]);
  }
}

// The aggregate's exposed grains: sparse bright chips and dark pores, each
// an ellipse inside one cell of a lattice (rotated by 30 degrees), so a
// point looks at its own cell only. A share of the cells holds a grain,
// their sizes, shapes, places and brightness drawn from the cell's hashes.
// Together with a matrix of low contrast they give the grey levels the
// positive kurtosis of real pavement.
[[gnu::always_inline]] inline float Grain(float x, float y, const FineTexture& t,
                                          std::uint32_t key) {
  const float u = (Octaves::kCosA * x - Octaves::kSinA * y) * t.grain_inv_cell;
  const float v = (Octaves::kSinA * x + Octaves::kCosA * y) * t.grain_inv_cell;
  std::int32_t iu = static_cast<std::int32_t>(u);
  std::int32_t iv = static_cast<std::int32_t>(v);
  iu -= u < static_cast<float>(iu);
  iv -= v < static_cast<float>(iv);
  const float fu = u - static_cast<float>(iu);
  const float fv = v - static_cast<float>(iv);
  const std::uint32_t hu = static_cast<std::uint32_t>(iu) * kHashX;
  const std::uint32_t hv = static_cast<std::uint32_t>(iv) * kHashY;
  const float kind = Lattice(hu, hv, key);
  const float a = Lattice(hu, hv, key ^ 0x9e3779b9u);
  const float b = Lattice(hu, hv, key ^ 0x85ebca6bu);
  const float c = Lattice(hu, hv, key ^ 0xc2b2ae35u);
  const float r = t.grain_r_min + (t.grain_r_max - t.grain_r_min) * c * c;
  const float du = fu - (r + (1.0f - 2.0f * r) * a);
  const float dv = fv - (r + (1.0f - 2.0f * r) * b);
  // An ellipse of axis ratio up to about 1.8 in any direction.
  const float e1 = 0.5f * (2.0f * a - 1.0f), e2 = 0.5f * (2.0f * b - 1.0f);
  const float q = (1.0f + e1) * du * du + (1.0f - e1) * dv * dv + 2.0f * e2 * du * dv;
  const float edge = (r * r - q) * t.grain_edge_inv;  // > 0 inside; about a pixel's ramp
  const float inside = 0.5f * (std::fabs(edge + 1.0f) - std::fabs(edge - 1.0f)) * 0.5f + 0.5f;
  const float pore = static_cast<float>(kind < t.grain_share * t.pore_share);
  const float chip = static_cast<float>(kind < t.grain_share) - pore;
  const float strength = 0.6f + 0.8f * c;
  return inside * strength * (chip * t.chip_amp - pore * t.pore_amp);
}

// Fine octaves (grit, sand) and the grains at every point; the smooth ones
// (mortar, stains) once per group of `group` consecutive points (the
// samples of one pixel, the group's first point at (gx[g], gy[g])), since
// they do not vary within a pixel and need no supersampling.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void NoiseRow(
    const float* __restrict x, const float* __restrict y, int n, int group,
    const float* __restrict gx, const float* __restrict gy, const std::uint32_t* keys,
    float stain_gain, const FineTexture& t, float* __restrict smooth, float* __restrict grey) {
  const std::uint32_t k0 = keys[0], k1 = keys[1], k2 = keys[2], k3 = keys[3], k6 = keys[6];
  const int groups = n / group;
  for (int g = 0; g < groups; ++g) {
    const float mortar = ValueNoise(gx[g], gy[g], Octaves::kMortar, k2) - 0.5f;
    const float stain = ValueNoise(gx[g], gy[g], Octaves::kStain, k3) - 0.5f;
    smooth[g] = 0.58f + t.mortar_amp * mortar + stain_gain * stain;
  }
  const float grit_x = t.grit_inv_cell_x, grit_y = t.grit_inv_cell_y;
  for (int i = 0; i < n; ++i) {
    const float bx = Octaves::kCosB * x[i] - Octaves::kSinB * y[i];
    const float by = Octaves::kSinB * x[i] + Octaves::kCosB * y[i];
    // Grit on an axis-aligned lattice, so a broom's striations run across the deck.
    const float grit = ValueNoise2(x[i] * grit_x, y[i] * grit_y, k0) - 0.5f;
    const float sand = ValueNoise(bx, by, Octaves::kSand, k1) - 0.5f;
    grey[i] = t.grit_amp * grit + t.sand_amp * sand + Grain(x[i], y[i], t, k6);
  }
  switch (group) {
    case 1:
      return AddSmooth<1>(smooth, groups, grey);
    case 4:
      return AddSmooth<4>(smooth, groups, grey);
    case 9:
      return AddSmooth<9>(smooth, groups, grey);
    case 16:
      return AddSmooth<16>(smooth, groups, grey);
    default:
      break;
  }
  for (int g = 0; g < groups; ++g) {
    for (int k = g * group; k < (g + 1) * group; ++k) grey[k] = ToLinear(grey[k] + smooth[g]);
  }
}

// Tined grooves: one 3 mm groove in each 19 mm cell along x, placed at
// random in its middle half, so the spacing runs from 9.5 to 28.5 mm (mean 19 mm).
constexpr float kTineCellM = 0.019f;
constexpr float kTineHalfWidthM = 0.0015f;
constexpr float kTineDarkening = 0.45f;
// Wet spots: a two-octave noise of 0.7 m cells above a threshold.
constexpr float kWetInvCell = 1.0f / 0.7f;
constexpr float kWetDarkening = 0.45f;
constexpr float kWetEdge = 0.03f;  // soft border, in noise units
// Linear grey of a patch's fresh mortar.
constexpr float kPatchGrey = 0.40f;
// The cell of the noise that makes a spot's edge ragged.
constexpr float kSpotEdgeInvCell = 1.0f / 0.04f;
// Half width of a patch's saw-cut seam.
constexpr float kSeamM = 0.004f;

inline float WetNoise(float x, float y, std::uint32_t key) {
  return 0.7f * ValueNoise(x, y, kWetInvCell, key) +
         0.3f * ValueNoise(x, y, 3.0f * kWetInvCell, key ^ 0x5bd1e995u);
}

inline float SmoothStep(float a, float b, float x) {
  const float r = (x - a) / (b - a);
  // Clamped to [0, 1] with fabs, so the loops over it stay branch-free and vectorise.
  const float t = 0.5f * (std::fabs(r) - std::fabs(r - 1.0f) + 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// How fast the wet noise can change: at most this much per metre of
// |dx| + |dy| (each value-noise octave 1.5 / cell: smoothstep's steepest
// slope times lattice values in [0, 1)).
constexpr float kWetSlope = (0.7f * 1.5f + 0.3f * 1.5f * 3.0f) * kWetInvCell;
// Pixels per chunk that WetRow bounds at once; a chunk below the threshold
// by more than the noise can change across it stays dry.
constexpr int kWetChunk = 16;
// Room for the float rounding of WetNoise against that bound.
constexpr float kWetMargin = 1e-3f;

// The wet noise at each chunk's first pixel (at (fx[c], fy[c])), with room
// for rounding: no pixel g of chunk c reaches above
// base[c] + kWetSlope (|gx[g] - fx[c]| + |gy[g] - fy[c]|).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void WetBases(
    const float* __restrict fx, const float* __restrict fy, int chunks, std::uint32_t key,
    float* __restrict base) {
  for (int c = 0; c < chunks; ++c) base[c] = WetNoise(fx[c], fy[c], key) + kWetMargin;
}

// Whether some pixel of groups [g0, g1) may reach the threshold, by that
// bound: branch-free, so that it vectorises.
inline bool MayBeWet(const float* __restrict gx, const float* __restrict gy, int g0, int g1,
                     float base, float threshold) {
  int may = 0;
  for (int g = g0; g < g1; ++g) {
    const float reach = std::fabs(gx[g] - gx[g0]) + std::fabs(gy[g] - gy[g0]);
    may |= static_cast<int>(base + kWetSlope * reach >= threshold);
  }
  return may != 0;
}

// Each group of G points times its group's factor; G fixed, so that the
// loop vectorises.
template <int G>
[[gnu::always_inline]] inline void DarkenGroupsOf(const float* __restrict factor, int groups,
                                                  float* __restrict grey) {
  for (int g = 0; g < groups; ++g) {
    for (int k = 0; k < G; ++k) grey[g * G + k] *= factor[g];
  }
}

[[gnu::always_inline]] inline void DarkenGroups(const float* __restrict factor, int groups,
                                                int group, float* __restrict grey) {
  switch (group) {
    case 1:
      return DarkenGroupsOf<1>(factor, groups, grey);
    case 4:
      return DarkenGroupsOf<4>(factor, groups, grey);
    case 9:
      return DarkenGroupsOf<9>(factor, groups, grey);
    case 16:
      return DarkenGroupsOf<16>(factor, groups, grey);
    default:
      break;
  }
  for (int g = 0; g < groups; ++g) {
    for (int k = g * group; k < (g + 1) * group; ++k) grey[k] *= factor[g];
  }
}

// The wet spots' darkening once per group of `group` points (the samples of
// one pixel): their 2 cm soft border does not vary within a pixel. Chunks
// that no spot reaches are left as they are (their darkening would be 1
// exactly: below the threshold the smoothstep is 0 to within rounding).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void WetRow(
    const float* __restrict gx, const float* __restrict gy, const float* __restrict base, int n,
    int group, std::uint32_t key, float threshold, float* __restrict dry, float* __restrict grey) {
  const int groups = n / group;
  for (int c = 0; c * kWetChunk < groups; ++c) {
    const int g0 = c * kWetChunk, g1 = std::min(groups, g0 + kWetChunk);
    if (!MayBeWet(gx, gy, g0, g1, base[c], threshold)) continue;
    for (int g = g0; g < g1; ++g) {
      const float m = SmoothStep(threshold, threshold + kWetEdge, WetNoise(gx[g], gy[g], key));
      dry[g] = 1.0f - kWetDarkening * m;
    }
    DarkenGroups(dry + g0, g1 - g0, group, grey + static_cast<size_t>(g0) * group);
  }
}

// Each finish's fine texture, its contrasts scaled by deck.texture_contrast.
// Broom is matched to road-surface photographs at the shipped camera's
// ground sampling (docs/simulator.md "Texture": `trisense texture`): a grey
// matrix of low contrast with its grit stretched across the deck, and about
// one grain in two 11 mm cells; smooth (trowelled) keeps a faint matrix and
// its pinholes; tined is broom with its grooves (Finish).
FineTexture FineTextureOf(const DeckConfig& deck) {
  const bool smooth = deck.finish == "smooth";
  const bool broom = deck.finish == "broom";
  const float gain = static_cast<float>(deck.texture_contrast);
  FineTexture t;
  t.grit_inv_cell_x = 1.0f / (broom ? 0.0015f : 0.003f);
  t.grit_inv_cell_y = 1.0f / (broom ? 0.012f : 0.003f);
  t.grit_amp = gain * (smooth ? 0.02f : 0.05f);
  t.sand_amp = gain * (smooth ? 0.03f : 0.08f);
  t.mortar_amp = gain * 0.05f;
  t.grain_inv_cell = 1.0f / 0.011f;
  t.grain_share = smooth ? 0.3f : 0.55f;
  t.pore_share = smooth ? 0.8f : 0.4f;
  t.grain_r_min = 0.08f;
  t.grain_r_max = 0.25f;
  t.grain_edge_inv = 1.0f / 0.004f;
  t.chip_amp = gain * 0.16f;
  t.pore_amp = gain * (smooth ? 0.18f : 0.16f);
  return t;
}

}  // namespace

DeckTexture::DeckTexture(const DeckConfig& deck, std::uint64_t seed)
    : deck_(deck),
      fine_(FineTextureOf(deck)),
      tined_(deck.finish == "tined"),
      joint_half_m_(static_cast<float>(0.5 * deck.joint_gap_m)) {
  TS_CHECK(deck.finish == "broom" || deck.finish == "tined" || deck.finish == "smooth")
      << "unknown deck finish " << deck.finish;
  const std::uint64_t key = HashKey(seed, static_cast<std::uint64_t>(Stream::kTexture));
  for (int i = 0; i < 7; ++i) keys_[i] = static_cast<std::uint32_t>(Mix64(key + i) >> 32);
  Rng rng(seed, 0, Stream::kTexture);
  // Cracks: meandering random walks of short segments that branch now and
  // then, each crack's width and darkness drawn from a range.
  for (int c = 0; c < deck.texture.crack_count; ++c) {
    const double half_width = rng.Uniform(0.0015, 0.0045);
    const float darkness = static_cast<float>(rng.Uniform(0.45, 0.8));
    struct Tip {
      double x, y, heading, half_width;
      int segments;
    };
    std::vector<Tip> tips = {
        {rng.Uniform(0.0, deck.length_m), rng.Uniform(-0.5 * deck.width_m, 0.5 * deck.width_m),
         rng.Uniform(0.0, 2.0 * M_PI), half_width, 10 + static_cast<int>(rng.Uniform() * 30)}};
    while (!tips.empty()) {
      Tip t = tips.back();
      tips.pop_back();
      for (int s = 0; s < t.segments; ++s) {
        const double len = rng.Uniform(0.01, 0.035);
        t.heading += rng.Normal(0.0, 0.35);
        const double nx = t.x + len * std::cos(t.heading);
        const double ny = t.y + len * std::sin(t.heading);
        AddCrack(t.x, t.y, nx, ny, t.half_width, darkness);
        t.x = nx;
        t.y = ny;
        t.half_width = std::max(0.0008, t.half_width * rng.Uniform(0.93, 1.02));
        if (tips.size() < 8 && rng.Uniform() < 0.04)
          tips.push_back({t.x, t.y,
                          t.heading + (rng.Uniform() < 0.5 ? -1.0 : 1.0) * rng.Uniform(0.4, 1.2),
                          0.7 * t.half_width, 4 + static_cast<int>(rng.Uniform() * 14)});
      }
    }
  }
  // Repair patches, from their own stream so the cracks stay as they were.
  Rng patch_rng(seed, 1, Stream::kTexture);
  for (int p = 0; p < deck.texture.patch_count; ++p) {
    const double half_x = 0.5 * patch_rng.Uniform(0.3, 1.2);
    const double half_y = 0.5 * patch_rng.Uniform(0.3, 1.2);
    const double cx = patch_rng.Uniform(0.0, deck.length_m);
    const double cy = patch_rng.Uniform(-0.5 * deck.width_m, 0.5 * deck.width_m);
    patches_.push_back({static_cast<float>(cx - half_x), static_cast<float>(cy - half_y),
                        static_cast<float>(cx + half_x), static_cast<float>(cy + half_y)});
  }
  // Oil spots and dark blotches, from their own stream: irregular soft discs.
  Rng oil_rng(seed, 3, Stream::kTexture);
  for (int o = 0; o < deck.texture.oil_spot_count; ++o) {
    Spot spot;
    spot.cx = static_cast<float>(oil_rng.Uniform(0.0, deck.length_m));
    spot.cy = static_cast<float>(oil_rng.Uniform(-0.5 * deck.width_m, 0.5 * deck.width_m));
    spot.radius_m = static_cast<float>(oil_rng.Uniform(0.04, 0.25));
    spot.darkness = static_cast<float>(oil_rng.Uniform(0.15, 0.4));
    spots_.push_back(spot);
  }
  // The wet spots' threshold: the noise's quantile over the deck that leaves
  // wet_fraction of it above.
  if (deck.texture.wet_fraction > 0.0) {
    std::vector<float> samples;
    Rng wet_rng(seed, 2, Stream::kTexture);
    for (int i = 0; i < 20000; ++i) {
      samples.push_back(WetNoise(
          static_cast<float>(wet_rng.Uniform(0.0, deck.length_m)),
          static_cast<float>(wet_rng.Uniform(-0.5 * deck.width_m, 0.5 * deck.width_m)), keys_[4]));
    }
    const auto at = samples.begin() +
                    static_cast<long>((1.0 - deck.texture.wet_fraction) * (samples.size() - 1));
    std::nth_element(samples.begin(), at, samples.end());
    wet_threshold_ = *at - 0.5f * kWetEdge;
  }
}

void DeckTexture::AddCrack(double ax, double ay, double bx, double by, double half_width,
                           float darkness) {
  const double grow = 2.0 * half_width;
  cracks_.push_back(
      {static_cast<float>(ax), static_cast<float>(ay), static_cast<float>(bx),
       static_cast<float>(by), static_cast<float>(half_width), darkness,
       static_cast<float>(std::min(ax, bx) - grow), static_cast<float>(std::min(ay, by) - grow),
       static_cast<float>(std::max(ax, bx) + grow), static_cast<float>(std::max(ay, by) + grow)});
}

void DeckTexture::GreyLevels(const float* x, const float* y, int n, int group, float* grey) const {
  TS_CHECK(group >= 1 && n % group == 0) << "points must come in whole groups";
  const auto groups = static_cast<size_t>(n / group);
  thread_local std::vector<float> gx, gy, smooth;
  gx.resize(groups);
  gy.resize(groups);
  smooth.resize(groups);
  for (size_t g = 0; g < groups; ++g) {
    gx[g] = x[g * group];
    gy[g] = y[g * group];
  }
  const float stain_gain = static_cast<float>(deck_.texture.stain_contrast);
  NoiseRow(x, y, n, group, gx.data(), gy.data(), keys_, stain_gain, fine_, smooth.data(), grey);
  Finish(x, gx.data(), gy.data(), n, group, grey);
  Details(x, y, n, grey);
}

// Grooves of a tined finish, point by point; wet spots, pixel by pixel (at
// each group's first point, gx, gy).
void DeckTexture::Finish(const float* x, const float* gx, const float* gy, int n, int group,
                         float* grey) const {
  if (tined_) {
    for (int i = 0; i < n; ++i) {
      const float cell = std::floor(x[i] / kTineCellM);
      const float jitter = Lattice(
          static_cast<std::uint32_t>(static_cast<std::int32_t>(cell)) * kHashX, 0u, keys_[5]);
      const float centre = (cell + 0.25f + 0.5f * jitter) * kTineCellM;
      const float d = std::abs(x[i] - centre) / kTineHalfWidthM;
      if (d < 1.0f) grey[i] *= 1.0f - kTineDarkening * (1.0f - d * d);
    }
  }
  if (deck_.texture.wet_fraction <= 0.0) return;
  const int groups = n / group;
  const int chunks = (groups + kWetChunk - 1) / kWetChunk;
  thread_local std::vector<float> dry, fx, fy, base;
  dry.resize(static_cast<size_t>(groups));
  for (std::vector<float>* v : {&fx, &fy, &base}) v->resize(static_cast<size_t>(chunks));
  for (int c = 0; c < chunks; ++c) {
    fx[c] = gx[c * kWetChunk];
    fy[c] = gy[c * kWetChunk];
  }
  WetBases(fx.data(), fy.data(), chunks, keys_[4], base.data());
  WetRow(gx, gy, base.data(), n, group, keys_[4], wet_threshold_, dry.data(), grey);
}

float DeckTexture::WetShare(float x, float y) const {
  if (deck_.texture.wet_fraction <= 0.0) return 0.0f;
  return SmoothStep(wet_threshold_, wet_threshold_ + kWetEdge, WetNoise(x, y, keys_[4]));
}

float DeckTexture::GreyLevel(float x, float y) const {
  float g = 0.0f;
  GreyLevels(&x, &y, 1, 1, &g);
  return g;
}

// Joints, patches and cracks: rare features, found for the batch's bounding
// box first, then for each stretch of kStretch points, so that a point is
// tested only against the features near its stretch. The approach slabs
// beyond the deck ends look like the deck; the end joints mark the boundary.
void DeckTexture::Details(const float* x, const float* y, int n, float* grey) const {
  // Bounding box from every 8th point and the last, grown by 5 cm: a batch is
  // a row of neighbouring samples a few millimetres apart.
  float min_x = x[n - 1], max_x = x[n - 1], min_y = y[n - 1], max_y = y[n - 1];
  for (int i = 0; i < n; i += 8) {
    min_x = std::min(min_x, x[i]);
    max_x = std::max(max_x, x[i]);
    min_y = std::min(min_y, y[i]);
    max_y = std::max(max_y, y[i]);
  }
  constexpr float kMarginM = 0.05f;
  const Features row =
      Near(Box{min_x - kMarginM, max_x + kMarginM, min_y - kMarginM, max_y + kMarginM});
  if (row.empty()) return;
  // A stretch's box is exact, grown by a centimetre against rounding.
  constexpr int kStretch = 32;
  constexpr float kStretchMarginM = 0.01f;
  for (int i0 = 0; i0 < n; i0 += kStretch) {
    const int i1 = std::min(n, i0 + kStretch);
    const PointBounds b = BoundsOf(x + i0, y + i0, static_cast<size_t>(i1 - i0));
    const Box box{b.min_x - kStretchMarginM, b.max_x + kStretchMarginM, b.min_y - kStretchMarginM,
                  b.max_y + kStretchMarginM};
    // A long batch may reach more features than a list holds: then each
    // stretch looks among all of them.
    const Features near = row.capped ? Near(box) : Near(box, row);
    if (!near.empty()) ApplyDetails(near, x + i0, y + i0, i1 - i0, grey + i0);
  }
}

bool DeckTexture::JointNear(const Box& box) const {
  const float spacing = static_cast<float>(deck_.texture.joint_spacing_m);
  const float length = static_cast<float>(deck_.length_m);
  const float half = joint_half_m_;
  bool near = box.min_x < half || box.max_x > length - half;
  if (spacing > 0.0f) {
    const float first = std::ceil((box.min_x - half) / spacing) * spacing;
    near = near || first <= box.max_x + half;
  }
  return near;
}

bool DeckTexture::Reaches(const Patch& p, const Box& box) {
  return p.max_x + kSeamM >= box.min_x && p.min_x - kSeamM <= box.max_x &&
         p.max_y + kSeamM >= box.min_y && p.min_y - kSeamM <= box.max_y;
}

DeckTexture::Features DeckTexture::Near(const Box& box) const {
  Features near;
  near.joint = JointNear(box);
  for (const Crack& c : cracks_) {
    if (!Reaches(c, box)) continue;
    if (near.n_cracks == Features::kMax) {
      near.capped = true;
      break;
    }
    near.cracks[near.n_cracks++] = &c;
  }
  for (const Patch& p : patches_) {
    if (!Reaches(p, box)) continue;
    if (near.n_patches == Features::kMax) {
      near.capped = true;
      break;
    }
    near.patches[near.n_patches++] = &p;
  }
  for (const Spot& sp : spots_) {
    if (!Reaches(sp, box)) continue;
    if (near.n_spots == Features::kMax) {
      near.capped = true;
      break;
    }
    near.spots[near.n_spots++] = &sp;
  }
  return near;
}

DeckTexture::Features DeckTexture::Near(const Box& box, const Features& among) const {
  Features near;
  near.joint = among.joint && JointNear(box);
  for (int k = 0; k < among.n_cracks; ++k) {
    if (Reaches(*among.cracks[k], box)) near.cracks[near.n_cracks++] = among.cracks[k];
  }
  for (int k = 0; k < among.n_patches; ++k) {
    if (Reaches(*among.patches[k], box)) near.patches[near.n_patches++] = among.patches[k];
  }
  for (int k = 0; k < among.n_spots; ++k) {
    if (Reaches(*among.spots[k], box)) near.spots[near.n_spots++] = among.spots[k];
  }
  return near;
}

void DeckTexture::ApplyDetails(const Features& near, const float* x, const float* y, int n,
                               float* grey) const {
  const float length = static_cast<float>(deck_.length_m);
  const float half_w = static_cast<float>(0.5 * deck_.width_m);
  const float spacing = static_cast<float>(deck_.texture.joint_spacing_m);
  for (int i = 0; i < n; ++i) {
    float g = grey[i];
    const bool on_deck = x[i] >= 0.0f && x[i] <= length && std::abs(y[i]) <= half_w;
    if (near.joint) {
      const float half = joint_half_m_;
      bool in_joint = std::abs(x[i]) < half || std::abs(x[i] - length) < half;
      if (spacing > 0.0f && on_deck) {
        const float r = std::fmod(x[i], spacing);
        in_joint = in_joint || r < half || spacing - r < half;
      }
      if (in_joint) g *= 0.6f;
    }
    for (int k = 0; k < near.n_patches; ++k) {
      const Patch* p = near.patches[k];
      // A patch: fresh mortar, lighter and flatter, behind a saw-cut seam.
      const float inside =
          std::min({x[i] - p->min_x, p->max_x - x[i], y[i] - p->min_y, p->max_y - y[i]});
      if (inside > kSeamM) {
        g = 0.5f * g + 0.5f * kPatchGrey;
      } else if (inside > -kSeamM) {
        g *= 0.55f;
      }
    }
    for (int k = 0; k < near.n_spots; ++k) {
      const Spot* sp = near.spots[k];
      // The edge wanders with a 4 cm noise: 0.7 to 1.3 times the radius.
      const float ragged = sp->radius_m * (0.7f + 0.6f * ValueNoise(x[i], y[i], kSpotEdgeInvCell,
                                                                    keys_[3] ^ 0x27d4eb2du));
      const float d = std::hypot(x[i] - sp->cx, y[i] - sp->cy);
      g *= 1.0f - sp->darkness * SmoothStep(ragged, 0.75f * ragged, d);
    }
    for (int k = 0; k < near.n_cracks; ++k) {
      const Crack* c = near.cracks[k];
      if (x[i] < c->min_x || x[i] > c->max_x || y[i] < c->min_y || y[i] > c->max_y) continue;
      const float dx = c->bx - c->ax;
      const float dy = c->by - c->ay;
      const float t =
          std::clamp(((x[i] - c->ax) * dx + (y[i] - c->ay) * dy) / (dx * dx + dy * dy), 0.0f, 1.0f);
      const float d = std::hypot(x[i] - (c->ax + t * dx), y[i] - (c->ay + t * dy));
      if (d < c->half_width_m)
        g *= 1.0f - c->darkness * (1.0f - d * d / (c->half_width_m * c->half_width_m));
    }
    grey[i] = g;
  }
}

}  // namespace trisense::sim
