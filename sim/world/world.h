#pragma once
// The synthetic world in the deck frame D (z = 0 is the deck surface, x along
// the deck, y across, z up): the textured deck, the metal plates with their
// black/red tops, and the rebar mats under the surface.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/io/rig.h"
#include "sim/scenario/scenario.h"
#include "sim/surface/deck_surface.h"
#include "sim/world/deck_texture.h"

namespace trisense::sim {

// A metal plate lying on the deck: a box of `thickness_m` whose top carries a
// a checkerboard of the catalogue's two colours, with a dot of the other
// colour at each cell's centre (checker X-junctions give FAST no corners; the
// dots do).
struct Plate {
  int id = 0;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double length_m = 0.3;  // along the plate's own u axis
  double width_m = 0.6;   // along its v axis
  double thickness_m = 0.006;
  double cos_yaw = 1.0;  // cached cos(yaw_rad), sin(yaw_rad)
  double sin_yaw = 0.0;
  // The plate at rest on the deck: its bottom face's centre, and its axes
  // (u along its length, v across, w the deck's normal under its centre).
  Eigen::Vector3d base_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d deck_from_plate = Eigen::Matrix3d::Identity();

  // Deck (x, y) -> plate (u, v), the plate's centre at the origin.
  Eigen::Vector2d ToPlate(const Eigen::Vector2d& xy) const {
    const Eigen::Vector2d d = xy - center_m;
    return {cos_yaw * d.x() + sin_yaw * d.y(), -sin_yaw * d.x() + cos_yaw * d.y()};
  }
  bool Contains(const Eigen::Vector2d& xy) const;
  // The point (u, v) of the plate at height w above its bottom face, deck frame.
  Eigen::Vector3d ToDeck(double u, double v, double w) const {
    return base_m + deck_from_plate * Eigen::Vector3d(u, v, w);
  }
  // Corners of the top face in the deck frame, in order around the plate:
  // (-l/2,-w/2), (+l/2,-w/2), (+l/2,+w/2), (-l/2,+w/2) in plate coordinates.
  std::array<Eigen::Vector3d, 4> TopCorners() const;
};

// One reinforcing bar: a horizontal cylinder that spans the deck.
struct RebarBar {
  bool along_x = false;       // true: the bar runs along x (longitudinal)
  double offset_m = 0.0;      // its y if along_x, else its x
  double top_depth_m = 0.05;  // depth of the top of the bar below the surface
  double diameter_m = 0.016;
};

// A point scatterer in the slab (a large aggregate, a void): GPR clutter.
struct Scatterer {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
  double depth_m = 0.0;
  double strength = 0.0;  // signed echo relative to a rebar's at the same range
};

class World {
 public:
  explicit World(const Scenario& scenario);
  // The scenario's deck and plates with the given bars instead of its rebar mats.
  World(const Scenario& scenario, std::vector<RebarBar> rebar);

  const DeckConfig& deck() const { return deck_; }
  const DeckSurface& surface() const { return surface_; }
  const std::vector<Plate>& plates() const { return plates_; }
  const std::vector<RebarBar>& rebar() const { return rebar_; }
  // gpr.clutter's scatterers, sorted by x; none without clutter.
  const std::vector<Scatterer>& scatterers() const { return scatterers_; }
  // The concrete's relative permittivity at x along the deck (deck.eps_r,
  // varied by deck.eps_r_sigma).
  double EpsR(double x) const;
  const core::LandmarkCatalogue& catalogue() const { return catalogue_; }
  const DeckTexture& texture() const { return texture_; }
  const LightingConfig& lighting() const { return lighting_; }
  const PlateFinishConfig& plate_finish() const { return plate_finish_; }

  // Linear-light albedo of a plate's top at plate coordinates (u, v), worn
  // by landmarks.wear: the red fades, the black greys, dirt spots gather.
  Rgb PlateTopAlbedo(const Plate& plate, double u, double v) const;
  // The same albedo at n deck points (x[k], y[k]) on `plate`'s top, in a
  // batch whose loop vectorises: channels to r[k], g[k], b[k].
  void PlateTopAlbedos(const Plate& plate, const float* x, const float* y, int n, float* r,
                       float* g, float* b) const;
  // Linear-light albedo of the plates' bare metal sides.
  Rgb PlateSideAlbedo() const { return {0.30f, 0.31f, 0.33f}; }

 private:
  DeckConfig deck_;
  DeckSurface surface_;
  DeckTexture texture_;
  std::vector<Plate> plates_;
  std::vector<RebarBar> rebar_;
  std::vector<Scatterer> scatterers_;
  // eps_r's variation: a sum of cosines (wavelength, phase) of unit variance.
  std::vector<std::pair<double, double>> eps_waves_;
  core::LandmarkCatalogue catalogue_;
  LightingConfig lighting_;
  PlateFinishConfig plate_finish_;
  std::array<Rgb, 2> top_linear_;  // the catalogue's colours as painted, worn
  std::uint32_t dirt_key_ = 0;
};

// sRGB 8-bit value -> linear light in [0, 1].
float SrgbToLinear(int value);
// Linear light in [0, 1] -> sRGB in [0, 255] (not rounded).
float LinearToSrgb(float linear);

}  // namespace trisense::sim
