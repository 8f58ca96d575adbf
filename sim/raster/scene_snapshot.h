#pragma once
// A still picture of a 3D scene of coloured points, polylines and triangles,
// rendered headless with OSMesa (software OpenGL): the viewer's world view as
// a PNG for reports and CI artifacts. The camera is a perspective look-at
// camera; FramingView places one above and to the side of the scene so that
// all of it is in the picture.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/io/image.h"

namespace trisense::sim {

struct SnapshotVertex {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  std::array<std::uint8_t, 3> rgb{{0, 0, 0}};
};

struct SnapshotScene {
  std::vector<SnapshotVertex> points;
  std::vector<std::vector<SnapshotVertex>> polylines;
  std::vector<std::array<SnapshotVertex, 3>> triangles;
  std::array<std::uint8_t, 3> background{{250, 250, 250}};
  float point_size_px = 2.0f;
  float line_width_px = 2.0f;
};

struct SnapshotView {
  Eigen::Vector3d eye = Eigen::Vector3d(0, 0, 10);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double vfov_deg = 40.0;
  int width = 1280;
  int height = 720;
};

// A view of the whole scene from above and to one side (`up` is the scene's up).
SnapshotView FramingView(const SnapshotScene& scene, const Eigen::Vector3d& up, int width,
                         int height);

core::ImageRgb8 RenderSnapshot(const SnapshotScene& scene, const SnapshotView& view);

}  // namespace trisense::sim
