#pragma once
// Ray-cast camera images of the world: every pixel is supersampled on an
// n x n grid through the distorted pinhole model, each sample shaded with the
// procedural albedo at its hit point, averaged in linear light, converted to
// sRGB, then sensor noise is added. Rows run in parallel; each pixel depends
// only on its own samples and noise key, so the bytes do not depend on the
// thread count.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/geometry/camera_model.h"
#include "core/geometry/rigid3.h"
#include "core/io/image.h"
#include "sim/camera/embree_scene.h"
#include "sim/world/world.h"

namespace trisense::sim {

class CameraRenderer {
 public:
  // `vignetting`: the lens's fall-off of brightness, 1 - vignetting (r / r_corner)^2
  // with r the distance from the principal point (0: none); `defocus_px`: the
  // sd of the lens's defocus blur, a Gaussian applied to the light before
  // the sensor's noise (0: sharp).
  CameraRenderer(const World& world, const core::CameraModel& camera, int supersampling,
                 double vignetting = 0.0, double defocus_px = 0.0);

  // One frame seen from `deck_from_cam`; noise is keyed by `noise_key`;
  // `gain` scales the scene's radiance before the sensor's response (the
  // frame-to-frame exposure change of an auto-exposure camera).
  core::ImageRgb8 Render(const core::Rigid3d& deck_from_cam, double noise_sigma,
                         std::uint64_t noise_key, int threads, double gain = 1.0) const;
  // One frame exposed while the camera moves through `exposure` (poses at
  // evenly spaced moments of the exposure): each pixel's samples are spread
  // over them, so the motion blurs the image (with one sample per pixel the
  // blur is dithered). The world's lighting (the cart's shadow, the plates'
  // glare) is applied at each sample's pose.
  core::ImageRgb8 Render(const std::vector<core::Rigid3d>& exposure, double noise_sigma,
                         std::uint64_t noise_key, int threads, double gain = 1.0) const;
  // The poses of image row v's exposure (as above, one or one per sample):
  // a rolling shutter reads the rows out one after another, so each row
  // sees the deck from where the camera was when it was exposed.
  using RowExposure = std::function<std::vector<core::Rigid3d>(int v)>;
  // One frame whose rows are exposed at their own poses (the cart's shadow
  // and the plates' glint too).
  core::ImageRgb8 Render(const RowExposure& exposure, double noise_sigma, std::uint64_t noise_key,
                         int threads, double gain = 1.0) const;
  // The same primary rays, intersected but not shaded: the floor of Render().
  // Returns the number of hits.
  size_t TraceOnly(const core::Rigid3d& deck_from_cam, int threads) const;
  // Per pixel: the fraction of its samples that hit a plate's top face; in
  // an exposure, each sample from its pose as Render() takes it.
  std::vector<float> PlateTopCoverage(const core::Rigid3d& deck_from_cam) const;
  std::vector<float> PlateTopCoverage(const std::vector<core::Rigid3d>& exposure) const;

  const core::CameraModel& camera() const { return camera_; }

 private:
  // Traces each row's samples from its exposure's poses (`exposure(v)`, or
  // `fixed` for every row when exposure is empty) and calls per_row(v, hits, poses).
  template <typename PerRow>
  void ForEachRow(const std::vector<core::Rigid3d>& fixed, const RowExposure& exposure, int threads,
                  PerRow&& per_row) const;

  core::ImageRgb8 RenderRows(const std::vector<core::Rigid3d>& fixed, const RowExposure& exposure,
                             double noise_sigma, std::uint64_t noise_key, int threads,
                             double gain) const;

  const World& world_;
  core::CameraModel camera_;
  int n_;  // samples per pixel along each axis
  double defocus_px_;
  EmbreeDevice device_;
  EmbreeScene scene_;
  // Samples per row, rounded up to whole packets of rays.
  size_t RowStride() const;

  // Unit ray directions in the camera frame, per sample: for each row, the
  // x, y and z planes, RowStride() each (the padding zero).
  std::vector<float> directions_;
  std::vector<float> falloff_;  // vignetting per pixel; empty without
};

}  // namespace trisense::sim
