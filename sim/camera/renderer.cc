#include "sim/camera/renderer.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "sim/camera/cart_shadow.h"
#include "sim/random/normal_table.h"
#include "sim/random/rng.h"
#include "sim/world/point_bounds.h"

namespace trisense::sim {

namespace {

int ResolveThreads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

// Linear light -> sRGB digital numbers through a small interpolated table
// (the exact curve is a pow per channel; the table's error is below 0.01 DN).
class SrgbTable {
 public:
  static constexpr int kSize = 4096;
  SrgbTable() {
    for (int i = 0; i <= kSize; ++i) table_[i] = LinearToSrgb(static_cast<float>(i) / kSize);
  }
  // `linear` below 5e5 (its table position must fit an int). Written with
  // the integer position clamped and no float clamp before the conversion,
  // so that loops over it vectorise (GCC keeps a branch otherwise).
  float operator()(float linear) const {
    const float f0 = linear * kSize;
    int i = static_cast<int>(f0);
    i = i < 0 ? 0 : i;
    i = i < kSize - 1 ? i : kSize - 1;
    float f = f0 < 0.0f ? 0.0f : f0;  // f0 clamped to [0, kSize]
    f = kSize < f ? static_cast<float>(kSize) : f;
    const float a = f - static_cast<float>(i);
    const float* const t = table_.data();
    return t[i] + a * (t[i + 1] - t[i]);
  }

 private:
  std::array<float, kSize + 1> table_;
};

const SrgbTable& Srgb() {
  static const SrgbTable table;
  return table;
}

// The rays of one image row's samples and their hits, in Embree's packets of
// 16 (structure of arrays): sample k is lane k % 16 of packet k / 16.
class RowHits {
 public:
  static constexpr size_t kLanes = 16;
  // Room for `samples` rays, with the fields that tracing leaves as they
  // are (tnear, time, mask, id, flags) set once.
  void Resize(size_t samples) {
    n_ = samples;
    packets_.resize((samples + kLanes - 1) / kLanes);
    for (RTCRayHit16& h : packets_) {
      for (size_t l = 0; l < kLanes; ++l) {
        h.ray.tnear[l] = 0.0f;
        h.ray.time[l] = 0.0f;
        h.ray.mask[l] = 0xFFFFFFFFu;
        h.ray.id[l] = 0;
        h.ray.flags[l] = 0;
      }
    }
  }
  size_t size() const { return n_; }
  size_t packets() const { return packets_.size(); }
  RTCRayHit16& packet(size_t i) { return packets_[i]; }
  const RTCRayHit16& packet(size_t i) const { return packets_[i]; }
  unsigned geom(size_t k) const { return packets_[k / kLanes].hit.geomID[k % kLanes]; }
  unsigned prim(size_t k) const { return packets_[k / kLanes].hit.primID[k % kLanes]; }

 private:
  size_t n_ = 0;
  std::vector<RTCRayHit16> packets_;
};

// The rays' origins and rotations, lane by lane for each packet of 16 rays
// that a row can hold. Sample k = u * S + i of row v is taken at exposure
// pose (u + v + i) mod P, so a packet's lanes depend only on where its first
// sample falls in its pixel (first mod S) and on (first / S + v) mod P: one
// template for each, S * P in all.
class ExposureRays {
 public:
  ExposureRays(const std::vector<core::Rigid3d>& exposure, size_t samples)
      : samples_(samples), poses_(exposure.size()), templates_(samples * poses_) {
    std::vector<Eigen::Matrix3f> rotations;
    for (const core::Rigid3d& pose : exposure)
      rotations.push_back(pose.RotationMatrix().cast<float>());
    for (size_t r = 0; r < samples_; ++r) {
      for (size_t c = 0; c < poses_; ++c) {
        Template& t = templates_[r * poses_ + c];
        for (size_t l = 0; l < RowHits::kLanes; ++l) {
          const size_t p = (c + (r + l) / samples_ + (r + l) % samples_) % poses_;
          for (int e = 0; e < 9; ++e) t.e[e][l] = rotations[p](e / 3, e % 3);
          for (int e = 0; e < 3; ++e)
            t.e[9 + e][l] = static_cast<float>(exposure[p].translation[e]);
        }
      }
    }
  }
  // The packet whose first sample is `first` of row v: its camera-frame
  // directions (dx, dy, dz) turned into the deck frame.
  void Set(size_t first, int v, const float* dx, const float* dy, const float* dz,
           RTCRayHit16& h) const {
    const size_t c = (first / samples_ + static_cast<size_t>(v)) % poses_;
    SetRays(templates_[(first % samples_) * poses_ + c], dx, dy, dz, h);
  }

 private:
  struct alignas(64) Template {
    float e[12][RowHits::kLanes];  // rotation row-major, then the origin
  };
  // Lane by lane over restrict pointers, so that it vectorises. The products
  // are summed in the order Eigen's 3x3 product sums them, x0 + (x1 + x2), so
  // the rays are those it gives.
  __attribute__((target_clones("avx2", "default"))) static void SetRays(
      const Template& __restrict t, const float* __restrict dx, const float* __restrict dy,
      const float* __restrict dz, RTCRayHit16& __restrict h) {
    for (size_t l = 0; l < RowHits::kLanes; ++l) {
      const float a = dx[l], b = dy[l], c = dz[l];
      h.ray.dir_x[l] = t.e[0][l] * a + (t.e[1][l] * b + t.e[2][l] * c);
      h.ray.dir_y[l] = t.e[3][l] * a + (t.e[4][l] * b + t.e[5][l] * c);
      h.ray.dir_z[l] = t.e[6][l] * a + (t.e[7][l] * b + t.e[8][l] * c);
      h.ray.org_x[l] = t.e[9][l];
      h.ray.org_y[l] = t.e[10][l];
      h.ray.org_z[l] = t.e[11][l];
      h.ray.tfar[l] = std::numeric_limits<float>::infinity();
      h.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      h.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
    }
  }

  size_t samples_, poses_;
  std::vector<Template> templates_;
};

// Per-thread buffers for one image row of samples.
struct RowBuffers {
  std::vector<float> x, y, grey;
  std::vector<float> light;        // share of the light that reaches the sample
  std::vector<float> glare;        // specular light off a plate's top
  std::vector<std::uint8_t> kind;  // Surface of each sample
  std::vector<std::int16_t> plate;
  std::vector<unsigned> casters;          // LightRow's, per exposure pose
  std::vector<std::uint8_t> inside;       // ShadeStretch's
  std::vector<std::uint8_t> mixed;        // ShadeRow's, per pixel
  std::vector<float> rgb;                 // each pixel's light, summed over its samples
  std::vector<std::int32_t> noise_index;  // ExposeRow's, per pixel and channel
  std::vector<int> tops;                  // per packet: how many samples hit a plate's top
  // The samples on a plate's top, in order, with their deck points and albedos.
  std::vector<std::int32_t> top;
  std::vector<float> top_x, top_y, top_r, top_g, top_b;
  size_t n = 0;  // samples in the row
  // Room for n samples, and for whole packets where ClassifyPackets writes.
  void Resize(size_t samples) {
    n = samples;
    const size_t padded = (n + RowHits::kLanes - 1) / RowHits::kLanes * RowHits::kLanes;
    x.resize(padded);
    y.resize(padded);
    grey.resize(padded);
    light.resize(n);
    glare.resize(padded);
    kind.resize(padded);
    plate.resize(padded);
  }
};

// The glossy paint's lobe: (reflected view ray . sun)^8.
inline float GlareLobe(float cosine) {
  const float c2 = cosine * cosine;
  const float c4 = c2 * c2;
  return c4 * c4;
}

// A row's surfaces, plates and hit points on the deck (z = 0), as
// EmbreeScene::Classify gives them, packet by packet; and how many samples
// of each packet hit a plate's top. Branch-free over whole packets (the
// padding lanes of the last are misses), each loop over values of one
// width, so that they vectorise.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void ClassifyPackets(
    const RTCRayHit16* __restrict packets, size_t count, unsigned deck_geom, float* __restrict x,
    float* __restrict y, std::uint8_t* __restrict kinds, std::int16_t* __restrict plate_of,
    int* __restrict tops) {
  constexpr size_t kL = RowHits::kLanes;
  constexpr auto kNone = static_cast<std::uint32_t>(Surface::kNone);
  constexpr auto kDeck = static_cast<std::uint32_t>(Surface::kDeck);
  constexpr auto kPlateTop = static_cast<std::uint32_t>(Surface::kPlateTop);
  static_assert(static_cast<std::uint32_t>(Surface::kPlateSide) == kPlateTop + 1);
  for (size_t j = 0; j < count; ++j) {
    const RTCRayHit16& h = packets[j];
    std::uint32_t kind[kL];
    std::int32_t plate[kL];
    for (size_t l = 0; l < kL; ++l) {
      const std::uint32_t geom = h.hit.geomID[l];
      const bool none = geom == RTC_INVALID_GEOMETRY_ID;
      const bool deck = geom == deck_geom;
      // Primitives 0-1 are a plate's top, the rest its sides.
      const std::uint32_t face = kPlateTop + static_cast<std::uint32_t>(h.hit.primID[l] >= 2);
      std::uint32_t k = deck ? kDeck : face;
      kind[l] = none ? kNone : k;
      const std::int32_t p = static_cast<std::int32_t>(geom - deck_geom) - 1;
      plate[l] = (none | deck) ? -1 : p;
      // A miss leaves tfar at infinity; its x, y are never used.
      const float t = none ? 0.0f : h.ray.tfar[l];
      x[j * kL + l] = h.ray.org_x[l] + t * h.ray.dir_x[l];
      y[j * kL + l] = h.ray.org_y[l] + t * h.ray.dir_y[l];
    }
    int n = 0;
    for (size_t l = 0; l < kL; ++l) {
      kinds[j * kL + l] = static_cast<std::uint8_t>(kind[l]);
      plate_of[j * kL + l] = static_cast<std::int16_t>(plate[l]);
      n += static_cast<int>(kind[l] == kPlateTop);
    }
    tops[j] = n;
  }
}

void ClassifyRow(const EmbreeScene& scene, const RowHits& hits, RowBuffers& row) {
  row.tops.resize(hits.packets());
  ClassifyPackets(&hits.packet(0), hits.packets(), scene.deck_geom(), row.x.data(), row.y.data(),
                  row.kind.data(), row.plate.data(), row.tops.data());
}

// The albedo of the row's samples on a plate's top (row.top_r/g/b, in the
// order of the samples), evaluated plate by plate in batches.
void PlateTopRow(const World& world, RowBuffers& row) {
  row.top.clear();
  for (size_t j = 0; j < row.tops.size(); ++j) {
    if (row.tops[j] == 0) continue;
    const size_t end = std::min(row.n, (j + 1) * RowHits::kLanes);
    for (size_t k = j * RowHits::kLanes; k < end; ++k) {
      if (row.kind[k] == static_cast<std::uint8_t>(Surface::kPlateTop))
        row.top.push_back(static_cast<std::int32_t>(k));
    }
  }
  const size_t n = row.top.size();
  for (std::vector<float>* v : {&row.top_x, &row.top_y, &row.top_r, &row.top_g, &row.top_b})
    v->resize(n);
  for (size_t t = 0; t < n; ++t) {
    row.top_x[t] = row.x[row.top[t]];
    row.top_y[t] = row.y[row.top[t]];
  }
  for (size_t t0 = 0; t0 < n;) {
    const std::int16_t plate = row.plate[row.top[t0]];
    size_t t1 = t0 + 1;
    while (t1 < n && row.plate[row.top[t1]] == plate) ++t1;
    world.PlateTopAlbedos(world.plates()[plate], &row.top_x[t0], &row.top_y[t0],
                          static_cast<int>(t1 - t0), &row.top_r[t0], &row.top_g[t0],
                          &row.top_b[t0]);
    t0 = t1;
  }
}

// The sun on one frame: the cart's shadow at each exposure pose and the
// glint off the plates' paint.
struct FrameLight {
  // `row_samples`: samples per image row, `samples` per pixel.
  FrameLight(const LightingConfig& lighting, const DeckSurface& surface, double plate_glare,
             const std::vector<core::Rigid3d>& exposure, size_t row_samples, int samples)
      : shadow_light(static_cast<float>(1.0 - lighting.cart_shadow)),
        glare(static_cast<float>(plate_glare)) {
    if (lighting.cart_shadow > 0.0) {
      // Shadow q is cast at exposure pose q mod P towards point q of the
      // sun's disc: P shadows for an exposure of P poses (one per sample),
      // one per sample for a single pose, so each pixel's samples see the
      // whole disc and its shadow's edge gets its penumbra.
      const size_t poses = exposure.size();
      const size_t count = poses > 1 ? poses : static_cast<size_t>(samples);
      for (size_t q = 0; q < count; ++q) {
        const core::Rigid3d& pose = exposure[q % poses];
        shadows.emplace_back(lighting, pose,
                             SunDiscOffset(static_cast<int>(q), static_cast<int>(count)),
                             surface.Height(pose.translation.x(), pose.translation.y()));
      }
      // Sample i of pixel (u, v) is taken at pose (u + v + i) mod P: each
      // pixel's samples spread over the exposure, in a different order in
      // each (ExposureRays traces them so); its shadow is shadow
      // (u + v + i) mod count.
      pose_pattern.resize(row_samples);
      for (size_t k = 0; k < row_samples; ++k) {
        const size_t u = k / static_cast<size_t>(samples), i = k % static_cast<size_t>(samples);
        pose_pattern[k] = static_cast<std::uint8_t>((u + i) % count);
      }
    }
    const double elevation = lighting.sun_elevation_deg * M_PI / 180.0;
    const double azimuth = lighting.sun_azimuth_deg * M_PI / 180.0;
    sun = Eigen::Vector3f(static_cast<float>(std::cos(elevation) * std::cos(azimuth)),
                          static_cast<float>(std::cos(elevation) * std::sin(azimuth)),
                          static_cast<float>(std::sin(elevation)));
  }
  bool lit() const { return !shadows.empty() || glare > 0.0f; }

  std::vector<CartShadow> shadows;  // one per pose or sample (above); empty without a shadow
  // Per sample of a row: its shadow in row 0, (u + i) mod count (in row v, plus v).
  std::vector<std::uint8_t> pose_pattern;
  float shadow_light;   // share of the light left in the shadow
  float glare;          // the glint's strength
  Eigen::Vector3f sun;  // towards the sun, deck frame
};

// Pixels per stretch of a row whose bounds on the deck pick the casters to
// test: about 7 cm of deck at 640 pixels, so most stretches have none.
constexpr int kStretchPixels = 32;

// The bounds of a stretch's samples (BoundsOf) hold its hits on the deck:
// a miss's point is the ray's origin, so the bounds may be larger than the
// hits' (the casters they pick are then more than need testing, never
// fewer).

// Each sample's light from whether it is in the shadow (`inside`, 0 or 1;
// a miss never is): shadow_light or 1, the grey times it. A float mask in
// place of a select, so that the loop vectorises: light * 1 + 0 and
// light * 0 + 1 are exact.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void ShadowLight(
    const std::uint8_t* __restrict inside, const std::uint8_t* __restrict kinds, size_t n,
    float shadow_light, float* __restrict light, float* __restrict grey) {
  for (size_t k = 0; k < n; ++k) {
    const int shaded =
        static_cast<int>(inside[k] != 0) & static_cast<int>(kinds[k] != 0);  // kNone is 0
    const auto f = static_cast<float>(shaded);
    light[k] = shadow_light * f + (1.0f - f);
    grey[k] *= light[k];
  }
}

// The shadow over samples [u0, u1) x samples of row v, for the casters
// that reach them at each exposure pose.
void ShadeStretch(const FrameLight& sun, const std::vector<unsigned>& casters, int u0, int u1,
                  int v, int samples, RowBuffers& row) {
  static_assert(static_cast<int>(Surface::kNone) == 0);
  const size_t k0 = static_cast<size_t>(u0) * samples;
  const size_t n = static_cast<size_t>(u1 - u0) * samples;
  const float* const x = row.x.data() + k0;
  const float* const y = row.y.data() + k0;
  row.inside.assign(n, 0);
  const size_t poses = sun.shadows.size();
  const size_t shift = static_cast<size_t>(v) % poses;
  for (size_t p = 0; p < poses; ++p) {
    if (casters[p] == 0) continue;
    // The samples taken at pose p: (pattern + v) mod P = p.
    const auto at = static_cast<std::uint8_t>((p + poses - shift) % poses);
    sun.shadows[p].MarkInside(x, y, static_cast<int>(n), casters[p], row.inside.data(),
                              sun.pose_pattern.data() + k0, at);
  }
  ShadowLight(row.inside.data(), row.kind.data() + k0, n, sun.shadow_light, row.light.data() + k0,
              row.grey.data() + k0);
}

// The sun's glint off a plate's top where the sun reaches (a shadowed
// sample's light is below 1), lane by lane: branch-free, so it vectorises.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void GlintPacket(
    const RTCRayHit16& __restrict h, size_t lanes, const Eigen::Vector3f& sun, float glare,
    const std::uint8_t* __restrict kinds, const float* __restrict light, float* __restrict glint) {
  const float sx = sun.x(), sy = sun.y(), sz = sun.z();
  for (size_t l = 0; l < lanes; ++l) {
    const float cosine = h.ray.dir_x[l] * sx + h.ray.dir_y[l] * sy - h.ray.dir_z[l] * sz;
    // The lobe is never negative: times 1 or 0 it is itself or +0, as a
    // select would give (a select of mixed widths does not vectorise).
    const int lit = (kinds[l] == static_cast<std::uint8_t>(Surface::kPlateTop)) &
                    (light[l] == 1.0f) & (cosine > 0.0f);
    glint[l] = glare * GlareLobe(cosine) * static_cast<float>(lit);
  }
}

// The cart's shadow takes its share of each sample's light (its grey too);
// the sun glints off the plates' paint where it is not shadowed. A sample is
// tested only against the casters whose shadow reaches its stretch of the row.
void LightRow(const FrameLight& sun, const RowHits& hits, int v, int samples, RowBuffers& row) {
  const float* const x = row.x.data();
  const float* const y = row.y.data();
  float* const light = row.light.data();
  float* const glint = row.glare.data();
  const std::uint8_t* const kinds = row.kind.data();
  std::vector<unsigned>& casters = row.casters;  // per exposure pose
  casters.assign(std::max<size_t>(sun.shadows.size(), 1), 0u);
  const int width = static_cast<int>(hits.size()) / samples;
  // A row that no shadow reaches is lit throughout.
  bool shaded_row = false;
  if (!sun.shadows.empty()) {
    const PointBounds b = BoundsOf(x, y, hits.size());
    for (const CartShadow& shadow : sun.shadows)
      shaded_row = shaded_row || shadow.Reaching(b.min_x, b.max_x, b.min_y, b.max_y) != 0;
  }
  for (int u0 = 0; shaded_row && u0 < width; u0 += kStretchPixels) {
    const int u1 = std::min(width, u0 + kStretchPixels);
    const size_t k = static_cast<size_t>(u0) * samples;
    const size_t n = static_cast<size_t>(u1 - u0) * samples;
    bool shaded_stretch = false;
    {
      const PointBounds b = BoundsOf(x + k, y + k, n);
      for (size_t p = 0; p < sun.shadows.size(); ++p) {
        casters[p] = sun.shadows[p].Reaching(b.min_x, b.max_x, b.min_y, b.max_y);
        shaded_stretch = shaded_stretch || casters[p] != 0;
      }
    }
    if (shaded_stretch) {
      ShadeStretch(sun, casters, u0, u1, v, samples, row);
    } else {
      std::fill(light + k, light + k + n, 1.0f);
    }
  }
  if (!shaded_row) std::fill(light, light + hits.size(), 1.0f);
  // Only the plates' tops glint: the other packets' glint is never read.
  if (sun.glare <= 0.0f) return;
  for (size_t first = 0; first < hits.size(); first += RowHits::kLanes) {
    if (row.tops[first / RowHits::kLanes] == 0) continue;
    GlintPacket(hits.packet(first / RowHits::kLanes),
                std::min(RowHits::kLanes, hits.size() - first), sun.sun, sun.glare, kinds + first,
                light + first, glint + first);
  }
}

// How the sensor turns a pixel's light into digital numbers.
struct Sensor {
  float inv_samples;                  // gain / samples per pixel
  const std::vector<float>& falloff;  // vignetting per pixel; empty without
  std::uint64_t noise_key;
  float sigma;  // noise, DN
  // With defocus: the frame's light and noise, filled row by row, converted
  // once blurred (null: each row converted at once).
  std::vector<float>* defocused = nullptr;
  std::vector<std::int32_t>* noise_of_frame = nullptr;
};

// Each pixel's grey summed over its S samples, times the concrete's tint,
// pixel by pixel (`rgb`, three floats a pixel); mixed[u] = 1 where a sample
// of pixel u is not on the deck (ShadeRow redoes those). S fixed, so that
// the loop over the pixels vectorises.
template <int S>
[[gnu::always_inline]] inline void DeckPixels(const float* __restrict grey,
                                              const std::uint8_t* __restrict kinds, int width,
                                              float* __restrict rgb,
                                              std::uint8_t* __restrict mixed) {
  for (int u = 0; u < width; ++u) {
    float sum = 0.0f;
    int deck = 1;
    for (int s = 0; s < S; ++s) {
      sum += grey[u * S + s];
      deck &= static_cast<int>(kinds[u * S + s] == static_cast<std::uint8_t>(Surface::kDeck));
    }
    rgb[3 * u] = sum * kConcreteTint.r;
    rgb[3 * u + 1] = sum * kConcreteTint.g;
    rgb[3 * u + 2] = sum * kConcreteTint.b;
    mixed[u] = static_cast<std::uint8_t>(deck ^ 1);
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void DeckRow(
    const float* grey, const std::uint8_t* kinds, int width, int samples, float* rgb,
    std::uint8_t* mixed) {
  switch (samples) {
    case 1:
      return DeckPixels<1>(grey, kinds, width, rgb, mixed);
    case 4:
      return DeckPixels<4>(grey, kinds, width, rgb, mixed);
    case 9:
      return DeckPixels<9>(grey, kinds, width, rgb, mixed);
    case 16:
      return DeckPixels<16>(grey, kinds, width, rgb, mixed);
    default:
      break;
  }
  for (int u = 0; u < width; ++u) mixed[u] = 1;
}

// Each pixel's light from its samples, summed in linear light (`rgb`, three
// floats a pixel): the pixels all on the deck by DeckRow, the others here,
// the deck's samples as grey that takes the tint once. The sums are in the
// same order either way, so a pixel's value does not depend on which.
void ShadeRow(const World& world, RowBuffers& row, bool lit, int samples, float* rgb) {
  const float* const grey = row.grey.data();
  const float* const light = row.light.data();
  const float* const glint = row.glare.data();
  const std::uint8_t* const kinds = row.kind.data();
  const Rgb side = world.PlateSideAlbedo();
  const int width = static_cast<int>(row.n) / samples;
  row.mixed.resize(static_cast<size_t>(width));
  DeckRow(grey, kinds, width, samples, rgb, row.mixed.data());
  size_t t = 0;  // the next sample on a plate's top (PlateTopRow's order)
  for (int u = 0; u < width; ++u) {
    if (row.mixed[u] == 0) continue;
    const size_t first = static_cast<size_t>(u) * samples;
    float deck_grey = 0.0f;
    float acc[3] = {0.0f, 0.0f, 0.0f};
    for (int s = 0; s < samples; ++s) deck_grey += grey[first + s];
    for (int s = 0; s < samples; ++s) {
      const size_t k = first + s;
      const auto kind = static_cast<Surface>(kinds[k]);
      if (kind != Surface::kDeck) deck_grey -= grey[k];
      const float share = lit ? light[k] : 1.0f;
      if (kind == Surface::kPlateTop) {
        const float spec = lit ? glint[k] : 0.0f;
        acc[0] += share * row.top_r[t] + spec;
        acc[1] += share * row.top_g[t] + spec;
        acc[2] += share * row.top_b[t] + spec;
        ++t;
      } else if (kind == Surface::kPlateSide) {
        acc[0] += share * side.r;
        acc[1] += share * side.g;
        acc[2] += share * side.b;
      }
    }
    float* const out = &rgb[3 * static_cast<size_t>(u)];
    out[0] = acc[0] + deck_grey * kConcreteTint.r;
    out[1] = acc[1] + deck_grey * kConcreteTint.g;
    out[2] = acc[2] + deck_grey * kConcreteTint.b;
  }
}

// Linear light (`linear`, scaled to the sensor's full well) to digital
// numbers: sRGB plus the sensor's noise (`sigma` DN times the table's
// deviate `noise_index`), rounded and clamped. Branch-free over restrict
// pointers, so it vectorises.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void ToDigitalNumbers(
    const float* __restrict linear, const std::int32_t* __restrict noise_index, int n, float sigma,
    std::uint8_t* __restrict out) {
  const SrgbTable& srgb = Srgb();
  const float* const normal = NormalTable::Get().data();
  for (int i = 0; i < n; ++i) {
    // Rounded, then clamped to [0, 255] as an integer: the same bytes as
    // clamping the value first.
    int dn = static_cast<int>(srgb(linear[i]) + sigma * normal[noise_index[i]] + 0.5f);
    dn = dn < 0 ? 0 : dn;
    out[i] = static_cast<std::uint8_t>(dn < 255 ? dn : 255);
  }
}

// Row v of the image from its pixels' light (`rgb`, summed over their
// samples; scaled in place): the exposure and the noise's hash pixel by
// pixel, then the conversion value by value.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void ExposeRow(
    float* __restrict rgb, std::int32_t* __restrict noise_index, int v, const Sensor& sensor,
    core::ImageRgb8& image) {
  const size_t first = static_cast<size_t>(v) * image.width;
  const float* const falloff = sensor.falloff.empty() ? nullptr : sensor.falloff.data() + first;
  for (int u = 0; u < image.width; ++u) {
    const float exposure =
        falloff == nullptr ? sensor.inv_samples : sensor.inv_samples * falloff[u];
    // One keyed hash per pixel gives the noise of all three channels.
    const std::uint64_t bits = Mix64(sensor.noise_key ^ static_cast<std::uint64_t>(first + u));
    for (int ch = 0; ch < 3; ++ch) {
      rgb[3 * u + ch] *= exposure;
      noise_index[3 * u + ch] =
          static_cast<std::int32_t>((bits >> (NormalTable::kBits * ch)) & (NormalTable::kSize - 1));
    }
  }
  if (sensor.defocused) {
    // The optics blur the light before the sensor: the row waits for the frame.
    std::copy_n(rgb, 3 * image.width, sensor.defocused->data() + 3 * first);
    std::copy_n(noise_index, 3 * image.width, sensor.noise_of_frame->data() + 3 * first);
    return;
  }
  ToDigitalNumbers(rgb, noise_index, 3 * image.width, sensor.sigma, image.Pixel(0, v));
}

// A Gaussian of sd `sigma` px over an interleaved RGB float image, separably,
// its border extended (a defocused lens spreads each point's light so).
void GaussianBlur(std::vector<float>& rgb, int width, int height, double sigma) {
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<float> kernel(2 * radius + 1);
  float sum = 0.0f;
  for (int i = -radius; i <= radius; ++i)
    sum += kernel[i + radius] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (float& k : kernel) k /= sum;
  std::vector<float> tmp(rgb.size());
  const auto pass = [&](const std::vector<float>& in, std::vector<float>& out, bool along_x) {
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        float acc[3] = {0.0f, 0.0f, 0.0f};
        for (int i = -radius; i <= radius; ++i) {
          const int uu = along_x ? std::clamp(u + i, 0, width - 1) : u;
          const int vv = along_x ? v : std::clamp(v + i, 0, height - 1);
          const float* p = &in[3 * (static_cast<size_t>(vv) * width + uu)];
          for (int c = 0; c < 3; ++c) acc[c] += kernel[i + radius] * p[c];
        }
        float* q = &out[3 * (static_cast<size_t>(v) * width + u)];
        for (int c = 0; c < 3; ++c) q[c] = acc[c];
      }
    }
  };
  pass(rgb, tmp, true);
  pass(tmp, rgb, false);
}

}  // namespace

CameraRenderer::CameraRenderer(const World& world, const core::CameraModel& camera,
                               int supersampling, double vignetting, double defocus_px)
    : world_(world),
      camera_(camera),
      n_(supersampling),
      defocus_px_(defocus_px),
      scene_(device_, world) {
  if (vignetting > 0.0) {
    const double corner_sq =
        std::max({camera.cx * camera.cx + camera.cy * camera.cy,
                  std::pow(camera.width - camera.cx, 2) + camera.cy * camera.cy,
                  camera.cx * camera.cx + std::pow(camera.height - camera.cy, 2),
                  std::pow(camera.width - camera.cx, 2) + std::pow(camera.height - camera.cy, 2)});
    falloff_.resize(static_cast<size_t>(camera.width) * camera.height);
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const double r_sq = std::pow(u + 0.5 - camera.cx, 2) + std::pow(v + 0.5 - camera.cy, 2);
        falloff_[static_cast<size_t>(v) * camera.width + u] =
            static_cast<float>(1.0 - vignetting * r_sq / corner_sq);
      }
    }
  }
  const size_t stride = RowStride();
  directions_.assign(stride * camera.height * 3, 0.0f);
  for (int v = 0; v < camera.height; ++v) {
    float* const dx = &directions_[static_cast<size_t>(v) * 3 * stride];
    float* const dy = dx + stride;
    float* const dz = dy + stride;
    size_t k = 0;
    for (int u = 0; u < camera.width; ++u) {
      for (int j = 0; j < n_; ++j) {
        for (int i = 0; i < n_; ++i, ++k) {
          const Eigen::Vector2d pixel(u - 0.5 + (i + 0.5) / n_, v - 0.5 + (j + 0.5) / n_);
          const Eigen::Vector3d d = camera.Unproject(pixel).normalized();
          dx[k] = static_cast<float>(d.x());
          dy[k] = static_cast<float>(d.y());
          dz[k] = static_cast<float>(d.z());
        }
      }
    }
  }
  Srgb();
  NormalTable::Get();
}

size_t CameraRenderer::RowStride() const {
  const size_t samples = static_cast<size_t>(camera_.width) * n_ * n_;
  return (samples + RowHits::kLanes - 1) / RowHits::kLanes * RowHits::kLanes;
}

// Traces the samples of each image row in packets of 16 and hands the hits
// to per_row(v, hits, poses); each sample from its exposure pose.
template <typename PerRow>
void CameraRenderer::ForEachRow(const std::vector<core::Rigid3d>& fixed,
                                const RowExposure& exposure, int threads, PerRow&& per_row) const {
  const size_t samples = static_cast<size_t>(n_) * n_;
  const std::optional<ExposureRays> fixed_rays =
      exposure ? std::nullopt : std::optional<ExposureRays>(std::in_place, fixed, samples);
  const size_t per_row_samples = static_cast<size_t>(camera_.width) * samples;
  const size_t stride = RowStride();
#pragma omp parallel num_threads(ResolveThreads(threads))
  {
    RowHits hits;
    hits.Resize(per_row_samples);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) int valid[RowHits::kLanes];
#pragma omp for schedule(dynamic, 4)
    for (int v = 0; v < camera_.height; ++v) {
      const std::vector<core::Rigid3d> row_poses = exposure ? exposure(v) : fixed;
      const std::optional<ExposureRays> row_rays =
          exposure ? std::optional<ExposureRays>(std::in_place, row_poses, samples) : std::nullopt;
      const ExposureRays& rays = exposure ? *row_rays : *fixed_rays;
      const float* const dx = &directions_[static_cast<size_t>(v) * 3 * stride];
      for (size_t first = 0; first < per_row_samples; first += RowHits::kLanes) {
        RTCRayHit16& h = hits.packet(first / RowHits::kLanes);
        rays.Set(first, v, dx + first, dx + stride + first, dx + 2 * stride + first, h);
        for (size_t l = 0; l < RowHits::kLanes; ++l)
          valid[l] = first + l < per_row_samples ? -1 : 0;
        rtcIntersect16(valid, scene_.get(), &context, &h);
      }
      per_row(v, hits, row_poses);
    }
  }
}

core::ImageRgb8 CameraRenderer::Render(const core::Rigid3d& deck_from_cam, double noise_sigma,
                                       std::uint64_t noise_key, int threads, double gain) const {
  return Render(std::vector<core::Rigid3d>{deck_from_cam}, noise_sigma, noise_key, threads, gain);
}

core::ImageRgb8 CameraRenderer::Render(const std::vector<core::Rigid3d>& exposure,
                                       double noise_sigma, std::uint64_t noise_key, int threads,
                                       double gain) const {
  return RenderRows(exposure, {}, noise_sigma, noise_key, threads, gain);
}

core::ImageRgb8 CameraRenderer::Render(const RowExposure& exposure, double noise_sigma,
                                       std::uint64_t noise_key, int threads, double gain) const {
  return RenderRows({}, exposure, noise_sigma, noise_key, threads, gain);
}

core::ImageRgb8 CameraRenderer::RenderRows(const std::vector<core::Rigid3d>& fixed,
                                           const RowExposure& exposure, double noise_sigma,
                                           std::uint64_t noise_key, int threads,
                                           double gain) const {
  core::ImageRgb8 image(camera_.width, camera_.height);
  const int samples = n_ * n_;
  const size_t row_samples = static_cast<size_t>(camera_.width) * samples;
  const LightingConfig& lighting = world_.lighting();
  const double glare = world_.plate_finish().glare;
  // One light for a fixed exposure; each row its own under a rolling shutter.
  const std::optional<FrameLight> fixed_sun =
      exposure ? std::nullopt
               : std::optional<FrameLight>(std::in_place, lighting, world_.surface(), glare, fixed,
                                           row_samples, samples);
  std::vector<float> defocused;
  std::vector<std::int32_t> noise_of_frame;
  if (defocus_px_ > 0.0) {
    defocused.resize(3 * static_cast<size_t>(camera_.width) * camera_.height);
    noise_of_frame.resize(defocused.size());
  }
  const Sensor sensor{static_cast<float>(gain) / static_cast<float>(samples),
                      falloff_,
                      Mix64(noise_key),
                      static_cast<float>(noise_sigma),
                      defocus_px_ > 0.0 ? &defocused : nullptr,
                      defocus_px_ > 0.0 ? &noise_of_frame : nullptr};
  ForEachRow(fixed, exposure, threads,
             [&](int v, const RowHits& hits, const std::vector<core::Rigid3d>& poses) {
               const std::optional<FrameLight> row_sun =
                   exposure ? std::optional<FrameLight>(std::in_place, lighting, world_.surface(),
                                                        glare, poses, row_samples, samples)
                            : std::nullopt;
               const FrameLight& sun = exposure ? *row_sun : *fixed_sun;
               thread_local RowBuffers row;
               row.Resize(hits.size());
               row.rgb.resize(3 * static_cast<size_t>(camera_.width));
               row.noise_index.resize(row.rgb.size());
               ClassifyRow(scene_, hits, row);
               world_.texture().GreyLevels(row.x.data(), row.y.data(),
                                           static_cast<int>(hits.size()), samples, row.grey.data());
               PlateTopRow(world_, row);
               const bool lit = sun.lit();
               if (lit) LightRow(sun, hits, v, samples, row);
               ShadeRow(world_, row, lit, samples, row.rgb.data());
               ExposeRow(row.rgb.data(), row.noise_index.data(), v, sensor, image);
             });
  if (defocus_px_ > 0.0) {
    GaussianBlur(defocused, camera_.width, camera_.height, defocus_px_);
    const size_t row = 3 * static_cast<size_t>(camera_.width);
    for (int v = 0; v < camera_.height; ++v)
      ToDigitalNumbers(defocused.data() + v * row, noise_of_frame.data() + v * row,
                       static_cast<int>(row), sensor.sigma, image.Pixel(0, v));
  }
  return image;
}

size_t CameraRenderer::TraceOnly(const core::Rigid3d& deck_from_cam, int threads) const {
  std::vector<size_t> hit_rows(camera_.height, 0);
  ForEachRow({deck_from_cam}, {}, threads, [&](int v, const RowHits& hits, const auto&) {
    size_t n = 0;
    for (size_t j = 0; j < hits.packets(); ++j) {
      const RTCRayHit16& h = hits.packet(j);
      const size_t lanes = std::min(RowHits::kLanes, hits.size() - j * RowHits::kLanes);
      for (size_t l = 0; l < lanes; ++l) n += h.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
    }
    hit_rows[v] = n;
  });
  size_t total = 0;
  for (size_t n : hit_rows) total += n;
  return total;
}

std::vector<float> CameraRenderer::PlateTopCoverage(const core::Rigid3d& deck_from_cam) const {
  return PlateTopCoverage(std::vector<core::Rigid3d>{deck_from_cam});
}

std::vector<float> CameraRenderer::PlateTopCoverage(
    const std::vector<core::Rigid3d>& exposure) const {
  std::vector<float> coverage(static_cast<size_t>(camera_.width) * camera_.height, 0.0f);
  const int samples = n_ * n_;
  ForEachRow(exposure, {}, 0, [&](int v, const RowHits& hits, const auto&) {
    for (int u = 0; u < camera_.width; ++u) {
      int top = 0;
      for (int s = 0; s < samples; ++s) {
        const size_t k = static_cast<size_t>(u) * samples + s;
        int plate = -1;
        top += scene_.Classify(hits.geom(k), hits.prim(k), &plate) == Surface::kPlateTop;
      }
      coverage[static_cast<size_t>(v) * camera_.width + u] =
          static_cast<float>(top) / static_cast<float>(samples);
    }
  });
  return coverage;
}

}  // namespace trisense::sim
