#include "sim/camera/cart_shadow.h"

#include <algorithm>
#include <cmath>

namespace trisense::sim {

CartShadow::CartShadow(const LightingConfig& lighting, const core::Rigid3d& deck_from_cam) {
  const Eigen::Matrix3d r = deck_from_cam.RotationMatrix();
  // Image up (-y of the camera) on the deck is the cart's forward direction.
  Eigen::Vector2d forward = (-r.col(1)).head<2>();
  if (forward.norm() < 1e-9) forward = r.col(2).head<2>();
  forward_ = forward.normalized().cast<float>();
  origin_ = deck_from_cam.translation.head<2>().cast<float>();
  const auto h = static_cast<float>(deck_from_cam.translation.z());
  boxes_ = {Box{-0.06f, 0.06f, -0.06f, 0.06f, h, h + 0.10f},
            Box{-0.70f, 0.0f, -0.02f, 0.02f, h + 0.03f, h + 0.07f},
            Box{-0.72f, -0.68f, -0.02f, 0.02f, 0.35f, h + 0.07f},
            Box{-1.60f, -0.70f, -0.30f, 0.30f, 0.10f, 0.35f}};
  // A caster point at height z shadows the deck point z cot(elevation) away
  // from the sun.
  const double elevation = lighting.sun_elevation_deg * M_PI / 180.0;
  const double azimuth = lighting.sun_azimuth_deg * M_PI / 180.0;
  const Eigen::Vector2f away(static_cast<float>(-std::cos(azimuth)),
                             static_cast<float>(-std::sin(azimuth)));
  const Eigen::Vector2f left(-forward_.y(), forward_.x());
  step_ = Eigen::Vector2f(away.dot(forward_), away.dot(left)) *
          static_cast<float>(std::cos(elevation) / std::sin(elevation));
  min_x_ = min_y_ = std::numeric_limits<float>::infinity();
  max_x_ = max_y_ = -std::numeric_limits<float>::infinity();
  for (const Box& b : boxes_) {
    for (float z : {b.min_z, b.max_z}) {
      min_x_ = std::min(min_x_, b.min_x + z * step_.x());
      max_x_ = std::max(max_x_, b.max_x + z * step_.x());
      min_y_ = std::min(min_y_, b.min_y + z * step_.y());
      max_y_ = std::max(max_y_, b.max_y + z * step_.y());
    }
  }
}

bool CartShadow::Contains(float x, float y) const {
  const Eigen::Vector2f d(x - origin_.x(), y - origin_.y());
  const float px = d.dot(forward_);
  const float py = forward_.x() * d.y() - forward_.y() * d.x();
  if (px < min_x_ || px > max_x_ || py < min_y_ || py > max_y_) return false;
  for (const Box& b : boxes_) {
    // The caster points above (px, py): p - z step for z in [min_z, max_z];
    // clip that segment to the box's footprint (Liang-Barsky).
    float lo = b.min_z, hi = b.max_z;
    const auto clip = [&](float p, float s, float min, float max) {
      if (std::abs(s) < 1e-9f) return p >= min && p <= max;
      float a = (p - max) / s, c = (p - min) / s;  // p - z s = max, = min
      if (a > c) std::swap(a, c);
      lo = std::max(lo, a);
      hi = std::min(hi, c);
      return lo <= hi;
    };
    if (clip(px, step_.x(), b.min_x, b.max_x) && clip(py, step_.y(), b.min_y, b.max_y))
      return true;
  }
  return false;
}

}  // namespace trisense::sim
