#include "sim/world/deck_texture.h"

#include <algorithm>
#include <cmath>

#include "core/io/check.h"
#include "sim/random/rng.h"
#include "sim/world/point_bounds.h"
#include "sim/world/value_noise.h"

namespace trisense::sim {

namespace {

// Octaves: aggregate (12 mm cells), fine aggregate (8 mm), mortar (30 mm) and
// stains (0.45 m). The two fine lattices are rotated against the deck axes
// and each other, so the texture shows no grid.
struct Octaves {
  static constexpr float kAggregate = 1.0f / 0.012f;
  static constexpr float kGrit = 1.0f / 0.008f;
  static constexpr float kMortar = 1.0f / 0.03f;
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

// Fine octaves (aggregate, grit) at every point; the smooth ones (mortar,
// stains) once per group of `group` consecutive points (the samples of one
// pixel, the group's first point at (gx[g], gy[g])), since they do not vary
// within a pixel and need no supersampling.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void NoiseRow(
    const float* __restrict x, const float* __restrict y, int n, int group,
    const float* __restrict gx, const float* __restrict gy, const std::uint32_t* keys,
    float stain_gain, float fine_gain, float* __restrict smooth, float* __restrict grey) {
  const std::uint32_t k0 = keys[0], k1 = keys[1], k2 = keys[2], k3 = keys[3];
  const int groups = n / group;
  for (int g = 0; g < groups; ++g) {
    const float mortar = ValueNoise(gx[g], gy[g], Octaves::kMortar, k2) - 0.5f;
    const float stain = ValueNoise(gx[g], gy[g], Octaves::kStain, k3) - 0.5f;
    smooth[g] = 0.58f + 0.10f * mortar + stain_gain * stain;
  }
  for (int i = 0; i < n; ++i) {
    const float ax = Octaves::kCosA * x[i] - Octaves::kSinA * y[i];
    const float ay = Octaves::kSinA * x[i] + Octaves::kCosA * y[i];
    const float bx = Octaves::kCosB * x[i] - Octaves::kSinB * y[i];
    const float by = Octaves::kSinB * x[i] + Octaves::kCosB * y[i];
    // A steep ramp, clamped to [-1, 1], turns the noise into stones of nearly
    // equal contrast with crisp borders, so every stone corner is about as
    // strong a feature as any other. The clamp is written with fabs so the
    // loop stays branch-free and vectorises.
    const float ramp = 4.0f * (ValueNoise(ax, ay, Octaves::kAggregate, k0) - 0.5f);
    const float stone = 0.5f * (std::fabs(ramp + 1.0f) - std::fabs(ramp - 1.0f));
    const float grit = ValueNoise(bx, by, Octaves::kGrit, k1) - 0.5f;
    grey[i] = fine_gain * (0.17f * stone + 0.10f * grit);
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
// Half widths of a joint and of a patch's saw-cut seam.
constexpr float kJointHalfM = 0.006f;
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

float FineGain(const DeckConfig& deck) {
  // A trowelled surface shows its aggregate faintly.
  return static_cast<float>(deck.texture_contrast * (deck.finish == "smooth" ? 0.3 : 1.0));
}

}  // namespace

DeckTexture::DeckTexture(const DeckConfig& deck, std::uint64_t seed)
    : deck_(deck), fine_gain_(FineGain(deck)), tined_(deck.finish == "tined") {
  TS_CHECK(deck.finish == "broom" || deck.finish == "tined" || deck.finish == "smooth")
      << "unknown deck finish " << deck.finish;
  const std::uint64_t key = HashKey(seed, static_cast<std::uint64_t>(Stream::kTexture));
  for (int i = 0; i < 6; ++i) keys_[i] = static_cast<std::uint32_t>(Mix64(key + i) >> 32);
  Rng rng(seed, 0, Stream::kTexture);
  // Hairline cracks: random walks of a few segments.
  for (int c = 0; c < deck.texture.crack_count; ++c) {
    double x = rng.Uniform(0.0, deck.length_m);
    double y = rng.Uniform(-0.5 * deck.width_m, 0.5 * deck.width_m);
    double heading = rng.Uniform(0.0, 2.0 * M_PI);
    const int segments = 3 + static_cast<int>(rng.Uniform() * 6);
    const double half_width = rng.Uniform(0.0008, 0.002);
    for (int s = 0; s < segments; ++s) {
      const double len = rng.Uniform(0.05, 0.25);
      heading += rng.Normal(0.0, 0.5);
      const double nx = x + len * std::cos(heading);
      const double ny = y + len * std::sin(heading);
      const double grow = 2.0 * half_width;
      cracks_.push_back(
          {static_cast<float>(x), static_cast<float>(y), static_cast<float>(nx),
           static_cast<float>(ny), static_cast<float>(half_width),
           static_cast<float>(std::min(x, nx) - grow), static_cast<float>(std::min(y, ny) - grow),
           static_cast<float>(std::max(x, nx) + grow), static_cast<float>(std::max(y, ny) + grow)});
      x = nx;
      y = ny;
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
  NoiseRow(x, y, n, group, gx.data(), gy.data(), keys_, stain_gain, fine_gain_, smooth.data(),
           grey);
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
  bool near = box.min_x < kJointHalfM || box.max_x > length - kJointHalfM;
  if (spacing > 0.0f) {
    const float first = std::ceil((box.min_x - kJointHalfM) / spacing) * spacing;
    near = near || first <= box.max_x + kJointHalfM;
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
      bool in_joint = std::abs(x[i]) < kJointHalfM || std::abs(x[i] - length) < kJointHalfM;
      if (spacing > 0.0f && on_deck) {
        const float r = std::fmod(x[i], spacing);
        in_joint = in_joint || r < kJointHalfM || spacing - r < kJointHalfM;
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
    for (int k = 0; k < near.n_cracks; ++k) {
      const Crack* c = near.cracks[k];
      if (x[i] < c->min_x || x[i] > c->max_x || y[i] < c->min_y || y[i] > c->max_y) continue;
      const float dx = c->bx - c->ax;
      const float dy = c->by - c->ay;
      const float t =
          std::clamp(((x[i] - c->ax) * dx + (y[i] - c->ay) * dy) / (dx * dx + dy * dy), 0.0f, 1.0f);
      const float d = std::hypot(x[i] - (c->ax + t * dx), y[i] - (c->ay + t * dy));
      if (d < c->half_width_m) g *= 1.0f - 0.6f * (1.0f - d / c->half_width_m);
    }
    grey[i] = g;
  }
}

}  // namespace trisense::sim
