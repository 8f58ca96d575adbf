#pragma once
// The principal axes of a set of 3D points (SVD of the centred points): the
// least-squares line through them is mean + t axis(0), the least-squares
// plane has normal axis(2).

#include <vector>

#include <Eigen/Core>

namespace trisense::core {

struct PrincipalAxes {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // unit columns, largest spread first
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();    // singular values, in that order

  Eigen::Vector3d LineDirection() const { return axes.col(0); }
  Eigen::Vector3d PlaneNormal() const { return axes.col(2); }
};

// Needs at least one point; two give a line, three not on one a plane.
PrincipalAxes FitPrincipalAxes(const std::vector<Eigen::Vector3d>& points);

}  // namespace trisense::core
