#pragma once
// An independent renderer of the same world with OSMesa (software OpenGL):
// the deck as a textured quad (the procedural texture sampled into a texture
// over the camera's footprint), plates as flat-coloured checker cells and
// grey sides. Used to cross-check the ray caster's geometry. Distortion-free
// cameras only (OpenGL has no lens model); supersampled by rendering at
// n times the resolution and box-filtering.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/io/image.h"
#include "sim/world/world.h"

namespace trisense::sim {

class OsmesaRasterizer {
 public:
  OsmesaRasterizer(const World& world, const core::CameraModel& camera, int supersampling);
  ~OsmesaRasterizer();
  OsmesaRasterizer(const OsmesaRasterizer&) = delete;
  OsmesaRasterizer& operator=(const OsmesaRasterizer&) = delete;

  core::ImageRgb8 Render(const core::Rigid3d& deck_from_cam);
  // Per pixel: the fraction of its samples that fall on a plate's top face.
  std::vector<float> PlateTopCoverage(const core::Rigid3d& deck_from_cam);

 private:
  struct Context;
  void SetCamera(const core::Rigid3d& deck_from_cam);
  void UploadDeckTexture(const core::Rigid3d& deck_from_cam);
  void DrawDeck();
  void DrawPlates(bool labels_only);

  const World& world_;
  core::CameraModel camera_;
  int n_;
  int width_, height_;  // of the supersampled buffer
  std::unique_ptr<Context> context_;
  double tex_x0_ = 0, tex_y0_ = 0, tex_size_m_ = 1;  // deck area the texture covers
};

}  // namespace trisense::sim
