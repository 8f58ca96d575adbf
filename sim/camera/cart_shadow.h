#pragma once
// The shadow that the survey cart, its mast and the camera cast on the deck
// in the sun (lighting.*). The casters are boxes fixed to the camera: a
// camera head just above the optical centre, a boom back to the mast, the
// mast, and the cart's body behind, out of the camera's view:
//
//   camera head  x in [-0.06, 0.06], y in [-0.06, 0.06], z in [h, h + 0.10]
//   boom         x in [-0.70, 0],    y in [-0.02, 0.02], z in [h + 0.03, h + 0.07]
//   mast         x in [-0.72, -0.68], y in [-0.02, 0.02], z in [0.35, h + 0.07]
//   body         x in [-1.60, -0.70], y in [-0.30, 0.30], z in [0.10, 0.35]
//
// in metres, in the cart frame: origin on the deck below the camera, x the
// camera's forward direction (image up) on the deck, z up, h the camera's
// height. A point on the deck is in shadow when the line towards the sun
// from it meets a caster. One CartShadow takes one direction to the sun;
// the renderer gives each sample of a pixel its own point of the sun's disc
// (SunDiscOffset), so the pixels along a shadow's edge average to its
// penumbra (about 1 cm wide under the camera head at 1.2 m).

#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"
#include "sim/scenario/scenario.h"

namespace trisense::sim {

class CartShadow {
 public:
  // The shadow for a camera at `deck_from_cam` (deck frame D, z up), the
  // sun moved by `sun_offset_rad` (elevation, azimuth on the sky) from the
  // centre of its disc.
  // `deck_z_m`: the deck's height under the camera (the casters stand on it,
  // and the points it shadows are taken at its height).
  CartShadow(const LightingConfig& lighting, const core::Rigid3d& deck_from_cam,
             const Eigen::Vector2d& sun_offset_rad = Eigen::Vector2d::Zero(),
             double deck_z_m = 0.0);

  // The casters whose shadow may reach into the deck box [min_x, max_x] x
  // [min_y, max_y], one bit each (0: no point of the box is in the shadow).
  unsigned Reaching(float min_x, float max_x, float min_y, float max_y) const {
    unsigned casters = 0;
    for (size_t i = 0; i < boxes_.size(); ++i) {
      const Box& b = boxes_[i];
      casters |= static_cast<unsigned>(min_x <= b.deck_max_x && max_x >= b.deck_min_x &&
                                       min_y <= b.deck_max_y && max_y >= b.deck_min_y)
                 << i;
    }
    return casters;
  }
  // Whether the deck point (x, y) lies in the shadow of the casters in
  // `casters` (from Reaching for a box that holds the point: the others'
  // shadows do not reach it).
  bool Contains(float x, float y, unsigned casters) const;
  // Contains for n points at once, branch-free so that it vectorises:
  // inside[k] |= 1 where (x[k], y[k]) is in the shadow and only[k] == value
  // (the samples taken at this shadow's pose).
  void MarkInside(const float* x, const float* y, int n, unsigned casters, std::uint8_t* inside,
                  const std::uint8_t* only, std::uint8_t value) const;

  static constexpr unsigned kAllCasters = 0xFu;  // every caster's bit

 private:
  struct Box {
    float min_x, max_x, min_y, max_y, min_z, max_z;
    float shadow_min_x = 0, shadow_max_x = 0, shadow_min_y = 0,
          shadow_max_y = 0;  // its shadow's bounds
    // ... in the deck frame, grown by a millimetre against rounding
    float deck_min_x = 0, deck_max_x = 0, deck_min_y = 0, deck_max_y = 0;
  };
  std::array<Box, 4> boxes_;
  Eigen::Vector2f origin_;    // the cart frame's origin in D
  Eigen::Vector2f forward_;   // its x axis in D
  Eigen::Vector2f step_;      // the shadow's shift per metre of caster height, cart frame
  Eigen::Vector2f inv_step_;  // 1 / step_ (0 where a component is 0)
};

// The sun's angular radius, radians (half of its 0.53 degrees).
inline constexpr double kSunRadiusRad = 0.00465;

// Point i of n spread evenly over the sun's disc (a Vogel spiral), as an
// (elevation, azimuth-on-the-sky) offset in radians from its centre.
Eigen::Vector2d SunDiscOffset(int i, int n);

}  // namespace trisense::sim
