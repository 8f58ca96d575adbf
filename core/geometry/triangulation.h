#pragma once
// Points from several calibrated views: the linear (DLT) solution and the
// checks a map point must pass (in front of every camera, enough parallax).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"

namespace trisense::core {

// One view of a point: the camera's pose and the point's undistorted
// normalised image coordinates (x/z, y/z).
struct ViewRay {
  Rigid3d cam_from_world;
  Eigen::Vector2d normalized;
};

// The point minimising the algebraic error of all views (DLT with SVD);
// nullopt for fewer than two views or a degenerate system.
std::optional<Eigen::Vector3d> TriangulateDlt(const std::vector<ViewRay>& views);

// Largest angle, in radians, between the rays from the camera centres to `x_in_world`.
double MaxParallaxRad(const std::vector<ViewRay>& views, const Eigen::Vector3d& x_in_world);

// Depth of `x_in_world` in the camera (its z in the camera frame).
inline double DepthIn(const Rigid3d& cam_from_world, const Eigen::Vector3d& x_in_world) {
  return (cam_from_world * x_in_world).z();
}

}  // namespace trisense::core
