#pragma once
// The deck's surface in the deck frame D: the nominal surface is z = 0, and
// a real deck rises above or falls below it by its crown (a cross slope
// falling away from the crown line on each side), its grade (a slope along
// x), a vertical curve (a parabola along x, crest or sag, centred on the
// deck) and the steps at its transverse joints (each joint's height
// mismatch drawn once per seed). Everything that touches the deck (the ray
// caster's mesh, the plates, the cart's wheels, the truth) asks it.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim/scenario/scenario.h"

namespace trisense::sim {

class DeckSurface {
 public:
  DeckSurface(const DeckConfig& deck, std::uint64_t seed);
  // The same surface with its joints' steps given (truth.json's deck_surface).
  DeckSurface(const DeckConfig& deck, std::vector<double> joint_x, std::vector<double> joint_step);

  // True when the deck is the plane z = 0.
  bool flat() const { return flat_; }
  // Height of the surface above z = 0 at (x, y), metres.
  double Height(double x, double y) const;
  // Unit normal (towards +z) at (x, y), from the surface's slopes (a joint's
  // step has none; on the crown line, the mean of the two sides').
  Eigen::Vector3d Normal(double x, double y) const;
  // The x of each transverse joint with a step, in order, and the step
  // there (the deck beyond it is higher by this much).
  const std::vector<double>& joint_x() const { return joint_x_; }
  const std::vector<double>& joint_step() const { return joint_step_; }
  // The surface over [x0, x1] x [y0, y1] as a triangle mesh: 5 cm cells on
  // the deck (a vertical curve's chords then err by under 0.1 mm at a 300 m
  // radius), 2 m beyond it, lines on the crown and either side of each
  // joint (its step a vertical face).
  void Mesh(double x0, double x1, double y0, double y1, std::vector<Eigen::Vector3f>* vertices,
            std::vector<Eigen::Vector3i>* triangles) const;

 private:
  DeckConfig deck_;
  bool flat_ = true;
  std::vector<double> joint_x_, joint_step_;
};

}  // namespace trisense::sim
