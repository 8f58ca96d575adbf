#pragma once
// The world as an Embree 3 scene: one large ground quad (the deck and its
// approaches) and a closed box per plate. Device and scene are RAII handles;
// Embree errors go through a callback to a CHECK, since a failing ray
// tracer is a broken invariant, not bad input.

#include <embree3/rtcore.h>

#include <vector>

#include "sim/world/world.h"

namespace trisense::sim {

// What a ray hit, from the geometry and primitive ids.
enum class Surface { kNone, kDeck, kPlateTop, kPlateSide };

class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }

 private:
  RTCDevice device_;
};

class EmbreeScene {
 public:
  EmbreeScene(const EmbreeDevice& device, const World& world);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene get() const { return scene_; }
  // The deck's geometry id; plates were attached after it, in order, so
  // their ids follow it.
  unsigned deck_geom() const { return deck_geom_; }
  // Classifies a hit; for plates also gives the plate index.
  Surface Classify(unsigned geom_id, unsigned prim_id, int* plate_index) const {
    if (geom_id == RTC_INVALID_GEOMETRY_ID) return Surface::kNone;
    if (geom_id == deck_geom_) return Surface::kDeck;
    *plate_index = static_cast<int>(geom_id - deck_geom_ - 1);
    return prim_id < 2 ? Surface::kPlateTop : Surface::kPlateSide;
  }

 private:
  void AddTriangles(RTCDevice device, const std::vector<Eigen::Vector3f>& vertices,
                    const std::vector<Eigen::Vector3i>& triangles);
  RTCScene scene_;
  unsigned deck_geom_ = RTC_INVALID_GEOMETRY_ID;
  std::vector<unsigned> plate_geoms_;
};

}  // namespace trisense::sim
