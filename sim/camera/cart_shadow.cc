#include "sim/camera/cart_shadow.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace trisense::sim {

Eigen::Vector2d SunDiscOffset(int i, int n) {
  if (n <= 1) return Eigen::Vector2d::Zero();
  const double r = kSunRadiusRad * std::sqrt((i + 0.5) / n);
  const double a = i * 2.399963229728653;  // the golden angle
  return {r * std::cos(a), r * std::sin(a)};
}

CartShadow::CartShadow(const LightingConfig& lighting, const core::Rigid3d& deck_from_cam,
                       const Eigen::Vector2d& sun_offset_rad, double deck_z_m) {
  const Eigen::Matrix3d r = deck_from_cam.RotationMatrix();
  // Image up (-y of the camera) on the deck is the cart's forward direction.
  Eigen::Vector2d forward = (-r.col(1)).head<2>();
  if (forward.norm() < 1e-9) forward = r.col(2).head<2>();
  forward_ = forward.normalized().cast<float>();
  origin_ = deck_from_cam.translation.head<2>().cast<float>();
  const auto h = static_cast<float>(deck_from_cam.translation.z() - deck_z_m);
  boxes_ = {Box{-0.06f, 0.06f, -0.06f, 0.06f, h, h + 0.10f},
            Box{-0.70f, 0.0f, -0.02f, 0.02f, h + 0.03f, h + 0.07f},
            Box{-0.72f, -0.68f, -0.02f, 0.02f, 0.35f, h + 0.07f},
            Box{-1.60f, -0.70f, -0.30f, 0.30f, 0.10f, 0.35f}};
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // A caster point at height z shadows the deck point z cot(elevation) away
  // from the sun.
  const double elevation = lighting.sun_elevation_deg * M_PI / 180.0 + sun_offset_rad.x();
  const double azimuth = lighting.sun_azimuth_deg * M_PI / 180.0 +
                         sun_offset_rad.y() / std::max(1e-6, std::cos(elevation));
  const Eigen::Vector2f away(static_cast<float>(-std::cos(azimuth)),
                             static_cast<float>(-std::sin(azimuth)));
  const Eigen::Vector2f left(-forward_.y(), forward_.x());
  step_ = Eigen::Vector2f(away.dot(forward_), away.dot(left)) *
          static_cast<float>(std::cos(elevation) / std::sin(elevation));
  for (int i = 0; i < 2; ++i) inv_step_[i] = std::abs(step_[i]) < 1e-9f ? 0.0f : 1.0f / step_[i];
  constexpr float kMarginM = 1e-3f;
  for (Box& b : boxes_) {
    b.shadow_min_x = b.shadow_min_y = kInf;
    b.shadow_max_x = b.shadow_max_y = -kInf;
    for (float z : {b.min_z, b.max_z}) {
      b.shadow_min_x = std::min(b.shadow_min_x, b.min_x + z * step_.x());
      b.shadow_max_x = std::max(b.shadow_max_x, b.max_x + z * step_.x());
      b.shadow_min_y = std::min(b.shadow_min_y, b.min_y + z * step_.y());
      b.shadow_max_y = std::max(b.shadow_max_y, b.max_y + z * step_.y());
    }
    b.deck_min_x = b.deck_min_y = kInf;
    b.deck_max_x = b.deck_max_y = -kInf;
    for (float px : {b.shadow_min_x, b.shadow_max_x}) {
      for (float py : {b.shadow_min_y, b.shadow_max_y}) {
        const Eigen::Vector2f p = origin_ + px * forward_ + py * left;
        b.deck_min_x = std::min(b.deck_min_x, p.x() - kMarginM);
        b.deck_max_x = std::max(b.deck_max_x, p.x() + kMarginM);
        b.deck_min_y = std::min(b.deck_min_y, p.y() - kMarginM);
        b.deck_max_y = std::max(b.deck_max_y, p.y() + kMarginM);
      }
    }
  }
}

bool CartShadow::Contains(float x, float y, unsigned casters) const {
  const Eigen::Vector2f d(x - origin_.x(), y - origin_.y());
  const float px = d.dot(forward_);
  const float py = forward_.x() * d.y() - forward_.y() * d.x();
  for (size_t i = 0; i < boxes_.size(); ++i) {
    if ((casters >> i & 1u) == 0) continue;
    const Box& b = boxes_[i];
    if (px < b.shadow_min_x || px > b.shadow_max_x || py < b.shadow_min_y || py > b.shadow_max_y)
      continue;
    // The caster points above (px, py): p - z step for z in [min_z, max_z];
    // clip that segment to the box's footprint (Liang-Barsky).
    float lo = b.min_z, hi = b.max_z;
    const auto clip = [&](float p, float inv_s, float min, float max) {
      if (inv_s == 0.0f) return p >= min && p <= max;
      float a = (p - max) * inv_s, c = (p - min) * inv_s;  // p - z s = max, = min
      if (a > c) std::swap(a, c);
      lo = std::max(lo, a);
      hi = std::min(hi, c);
      return lo <= hi;
    };
    if (clip(px, inv_step_.x(), b.min_x, b.max_x) && clip(py, inv_step_.y(), b.min_y, b.max_y))
      return true;
  }
  return false;
}

namespace {

// One caster box against n points in the cart frame (px, py), as Contains
// tests it: the Liang-Barsky clip with selects in place of its branches
// (std::min and std::max are its swap; a clip in an axis whose step is 0
// is the footprint's bounds).
// One axis of the clip: the caster heights [lo, hi] whose point p - z s
// lies in [min, max] (s = 1 / inv), narrowed; kClip false: the step is 0,
// and p itself must lie there.
template <bool kClip>
[[gnu::always_inline]] inline bool ClipAxis(float p, float inv, float min, float max, float& lo,
                                            float& hi) {
  if constexpr (kClip) {
    const float a = (p - max) * inv, c = (p - min) * inv;
    lo = std::max(lo, std::min(a, c));
    hi = std::min(hi, std::max(c, a));
    return lo <= hi;
  } else {
    return (p >= min) & (p <= max);
  }
}

template <bool kClipX, bool kClipY>
[[gnu::always_inline]] inline void MarkBox(const float* __restrict px, const float* __restrict py,
                                           int n, float min_x, float max_x, float min_y,
                                           float max_y, float min_z, float max_z,
                                           const float (&shadow)[4], float inv_x, float inv_y,
                                           const std::uint8_t* __restrict only, std::uint8_t value,
                                           std::uint8_t* __restrict inside) {
  for (int k = 0; k < n; ++k) {
    const float p = px[k], q = py[k];
    const bool near = (p >= shadow[0]) & (p <= shadow[1]) & (q >= shadow[2]) & (q <= shadow[3]);
    float lo = min_z, hi = max_z;
    const bool ok_x = ClipAxis<kClipX>(p, inv_x, min_x, max_x, lo, hi);
    const bool ok_y = ClipAxis<kClipY>(q, inv_y, min_y, max_y, lo, hi);
    inside[k] |= static_cast<std::uint8_t>(near & ok_x & ok_y & (only[k] == value));
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void ToCart(
    const float* __restrict x, const float* __restrict y, int n, float ox, float oy, float fx,
    float fy, float* __restrict px, float* __restrict py) {
  for (int k = 0; k < n; ++k) {
    const float dx = x[k] - ox, dy = y[k] - oy;
    px[k] = dx * fx + dy * fy;
    py[k] = fx * dy - fy * dx;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void MarkBoxes(
    const float* px, const float* py, int n, float min_x, float max_x, float min_y, float max_y,
    float min_z, float max_z, const float (&shadow)[4], float inv_x, float inv_y,
    const std::uint8_t* only, std::uint8_t value, std::uint8_t* inside) {
  const bool clip_x = inv_x != 0.0f, clip_y = inv_y != 0.0f;
  if (clip_x && clip_y) {
    MarkBox<true, true>(px, py, n, min_x, max_x, min_y, max_y, min_z, max_z, shadow, inv_x, inv_y,
                        only, value, inside);
  } else if (clip_x) {
    MarkBox<true, false>(px, py, n, min_x, max_x, min_y, max_y, min_z, max_z, shadow, inv_x, inv_y,
                         only, value, inside);
  } else if (clip_y) {
    MarkBox<false, true>(px, py, n, min_x, max_x, min_y, max_y, min_z, max_z, shadow, inv_x, inv_y,
                         only, value, inside);
  } else {
    MarkBox<false, false>(px, py, n, min_x, max_x, min_y, max_y, min_z, max_z, shadow, inv_x, inv_y,
                          only, value, inside);
  }
}

}  // namespace

void CartShadow::MarkInside(const float* x, const float* y, int n, unsigned casters,
                            std::uint8_t* inside, const std::uint8_t* only,
                            std::uint8_t value) const {
  thread_local std::vector<float> px, py;
  px.resize(static_cast<size_t>(n));
  py.resize(static_cast<size_t>(n));
  ToCart(x, y, n, origin_.x(), origin_.y(), forward_.x(), forward_.y(), px.data(), py.data());
  for (size_t i = 0; i < boxes_.size(); ++i) {
    if ((casters >> i & 1u) == 0) continue;
    const Box& b = boxes_[i];
    const float shadow[4] = {b.shadow_min_x, b.shadow_max_x, b.shadow_min_y, b.shadow_max_y};
    MarkBoxes(px.data(), py.data(), n, b.min_x, b.max_x, b.min_y, b.max_y, b.min_z, b.max_z, shadow,
              inv_step_.x(), inv_step_.y(), only, value, inside);
  }
}

}  // namespace trisense::sim
