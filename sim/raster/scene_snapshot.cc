#include "sim/raster/scene_snapshot.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "core/io/check.h"

namespace trisense::sim {

namespace {

template <typename Fn>
void ForEachVertex(const SnapshotScene& scene, Fn fn) {
  for (const SnapshotVertex& v : scene.points) fn(v);
  for (const auto& line : scene.polylines) {
    for (const SnapshotVertex& v : line) fn(v);
  }
  for (const auto& tri : scene.triangles) {
    for (const SnapshotVertex& v : tri) fn(v);
  }
}

void Vertex(const SnapshotVertex& v) {
  glColor3ub(v.rgb[0], v.rgb[1], v.rgb[2]);
  glVertex3d(v.p.x(), v.p.y(), v.p.z());
}

}  // namespace

SnapshotView FramingView(const SnapshotScene& scene, const Eigen::Vector3d& up, int width,
                         int height) {
  Eigen::AlignedBox3d box;
  ForEachVertex(scene, [&](const SnapshotVertex& v) { box.extend(v.p); });
  SnapshotView view;
  view.width = width;
  view.height = height;
  view.up = up.normalized();
  if (box.isEmpty()) return view;
  view.target = box.center();
  const double radius = std::max(0.5 * box.diagonal().norm(), 1e-3);
  // The scene's longest horizontal extent runs across the picture; look at it
  // from 30 degrees above, square to that extent.
  const Eigen::Vector3d size = box.sizes();
  Eigen::Vector3d along = Eigen::Vector3d::Zero();
  along[size.x() >= size.y() ? 0 : 1] = 1.0;
  along = (along - along.dot(view.up) * view.up).normalized();
  const Eigen::Vector3d side = view.up.cross(along).normalized();
  const double elevation = 30.0 * std::numbers::pi / 180.0;
  const double half_fov = 0.5 * view.vfov_deg * std::numbers::pi / 180.0;
  const double aspect = static_cast<double>(width) / height;
  const double distance =
      radius / std::sin(std::min(half_fov, std::atan(aspect * std::tan(half_fov))));
  view.eye = view.target + distance * (std::cos(elevation) * -side + std::sin(elevation) * view.up);
  return view;
}

core::ImageRgb8 RenderSnapshot(const SnapshotScene& scene, const SnapshotView& view) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  TS_CHECK(ctx != nullptr) << "OSMesaCreateContextExt failed";
  std::vector<std::uint8_t> rgba(static_cast<size_t>(view.width) * view.height * 4);
  TS_CHECK(OSMesaMakeCurrent(ctx, rgba.data(), GL_UNSIGNED_BYTE, view.width, view.height))
      << "OSMesaMakeCurrent failed";
  glViewport(0, 0, view.width, view.height);
  glClearColor(scene.background[0] / 255.0f, scene.background[1] / 255.0f,
               scene.background[2] / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // Perspective projection and look-at, as gluPerspective and gluLookAt.
  const double distance = (view.eye - view.target).norm();
  const double near = std::max(1e-3, 0.01 * distance);
  const double far = 100.0 * distance;
  const double f = 1.0 / std::tan(0.5 * view.vfov_deg * std::numbers::pi / 180.0);
  const double aspect = static_cast<double>(view.width) / view.height;
  Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
  projection(0, 0) = f / aspect;
  projection(1, 1) = f;
  projection(2, 2) = (far + near) / (near - far);
  projection(2, 3) = 2.0 * far * near / (near - far);
  projection(3, 2) = -1.0;
  const Eigen::Vector3d forward = (view.target - view.eye).normalized();
  const Eigen::Vector3d right = forward.cross(view.up).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  Eigen::Matrix4d look = Eigen::Matrix4d::Identity();
  look.block<1, 3>(0, 0) = right.transpose();
  look.block<1, 3>(1, 0) = up.transpose();
  look.block<1, 3>(2, 0) = -forward.transpose();
  look.block<3, 1>(0, 3) = -look.block<3, 3>(0, 0) * view.eye;
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection.data());  // Eigen is column-major, as OpenGL
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(look.data());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_LIGHTING);
  glShadeModel(GL_SMOOTH);

  glBegin(GL_TRIANGLES);
  for (const auto& tri : scene.triangles) {
    for (const SnapshotVertex& v : tri) Vertex(v);
  }
  glEnd();
  glLineWidth(scene.line_width_px);
  for (const auto& line : scene.polylines) {
    glBegin(GL_LINE_STRIP);
    for (const SnapshotVertex& v : line) Vertex(v);
    glEnd();
  }
  glPointSize(scene.point_size_px);
  glBegin(GL_POINTS);
  for (const SnapshotVertex& v : scene.points) Vertex(v);
  glEnd();
  glFinish();

  // OpenGL's first row is the bottom one.
  core::ImageRgb8 image(view.width, view.height);
  for (int y = 0; y < view.height; ++y) {
    const std::uint8_t* src = &rgba[static_cast<size_t>(view.height - 1 - y) * view.width * 4];
    for (int x = 0; x < view.width; ++x) std::copy_n(src + 4 * x, 3, image.Pixel(x, y));
  }
  OSMesaDestroyContext(ctx);
  return image;
}

}  // namespace trisense::sim
