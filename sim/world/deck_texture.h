#pragma once
// Procedural concrete: evaluated at the hit point in deck coordinates, so it
// has no resolution limit. Aggregate speckle at millimetre to centimetre
// scale, larger stains, hairline cracks and joints; a finish (broom: the
// aggregate and grit; tined: transverse grooves; smooth: trowelled, faint),
// wet spots and repair patches; deterministic from the seed. Evaluated in batches (a row of ray
// hits at a time) so the compiler can vectorise the noise.

#include <cstdint>
#include <vector>

#include "sim/scenario/scenario.h"

namespace trisense::sim {

struct Rgb {
  float r = 0.0f, g = 0.0f, b = 0.0f;
};

// A finish's fine texture: the matrix's octaves (in sRGB grey) and the
// aggregate's grains (cell units: radii and the edge's ramp).
struct FineTexture {
  float grit_inv_cell_x = 0.0f, grit_inv_cell_y = 0.0f;  // 1 / the grit's cell, along x and y
  float grit_amp = 0.0f, sand_amp = 0.0f, mortar_amp = 0.0f;
  float grain_inv_cell = 0.0f;  // 1 / the grains' lattice cell
  float grain_share = 0.0f;     // share of cells holding a grain
  float pore_share = 0.0f;      // share of the grains that are dark pores
  float grain_r_min = 0.0f, grain_r_max = 0.0f;
  float grain_edge_inv = 0.0f;  // 1 / the ramp of a grain's edge in squared cell units
  float chip_amp = 0.0f, pore_amp = 0.0f;
};

// Colour of the concrete relative to its grey level.
inline constexpr Rgb kConcreteTint = {1.0f, 0.98f, 0.93f};

class DeckTexture {
 public:
  DeckTexture(const DeckConfig& deck, std::uint64_t seed);

  // Linear-light grey level of the deck at n points (x[i], y[i]), deck frame,
  // metres. The points come in groups of `group` (the samples of one pixel):
  // the smooth octaves are evaluated once per group.
  void GreyLevels(const float* x, const float* y, int n, int group, float* grey) const;
  // One point; the same values as GreyLevels.
  float GreyLevel(float x, float y) const;
  // How wet the deck is at (x, y): 0 dry, 1 inside a wet spot.
  float WetShare(float x, float y) const;

 private:
  struct Crack {
    float ax, ay, bx, by;  // segment end points
    float half_width_m;
    float darkness;                    // the share of light it takes at its centre line
    float min_x, min_y, max_x, max_y;  // bounding box grown by the width
  };
  struct Patch {
    float min_x, min_y, max_x, max_y;
  };
  // An oil spot or dark blotch: a disc whose edge the stain noise makes ragged.
  struct Spot {
    float cx, cy, radius_m, darkness;
  };
  struct Box {
    float min_x, max_x, min_y, max_y;
  };
  // The joints, cracks and patches that may reach a box (at most kMax of
  // each; `capped`: some were left out).
  struct Features {
    static constexpr int kMax = 64;
    bool joint = false;
    bool capped = false;
    int n_cracks = 0, n_patches = 0, n_spots = 0;
    const Crack* cracks[kMax];
    const Patch* patches[kMax];
    const Spot* spots[kMax];
    bool empty() const { return !joint && n_cracks == 0 && n_patches == 0 && n_spots == 0; }
  };
  void Finish(const float* x, const float* gx, const float* gy, int n, int group,
              float* grey) const;
  void Details(const float* x, const float* y, int n, float* grey) const;
  bool JointNear(const Box& box) const;
  static bool Reaches(const Crack& c, const Box& box) {
    return c.max_x >= box.min_x && c.min_x <= box.max_x && c.max_y >= box.min_y &&
           c.min_y <= box.max_y;
  }
  // A patch with its seam.
  static bool Reaches(const Patch& p, const Box& box);
  // A spot with its ragged edge.
  static bool Reaches(const Spot& s, const Box& box) {
    const float r = kSpotReach * s.radius_m;
    return s.cx + r >= box.min_x && s.cx - r <= box.max_x && s.cy + r >= box.min_y &&
           s.cy - r <= box.max_y;
  }
  static constexpr float kSpotReach = 1.3f;  // a spot's ragged edge reaches this x its radius
  // The deck's features near `box`; those of `among` near it.
  Features Near(const Box& box) const;
  Features Near(const Box& box, const Features& among) const;
  // Darkens the n points by the features in `near` (the joints, the patches'
  // seams and mortar, the cracks).
  void ApplyDetails(const Features& near, const float* x, const float* y, int n, float* grey) const;

  void AddCrack(double ax, double ay, double bx, double by, double half_width, float darkness);

  DeckConfig deck_;
  FineTexture fine_;
  bool tined_ = false;
  float joint_half_m_ = 0.006f;  // half a joint's open gap
  float wet_threshold_ = 1.0f;
  std::uint32_t keys_[7];
  std::vector<Crack> cracks_;
  std::vector<Patch> patches_;
  std::vector<Spot> spots_;
};

}  // namespace trisense::sim
