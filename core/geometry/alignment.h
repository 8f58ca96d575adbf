#pragma once
// Least-squares alignment of corresponding 3D points (Umeyama 1991): the
// similarity or rigid transform b_from_a minimising sum |b_i - T a_i|^2
// (Eigen::umeyama, as a Sim3d).

#include <vector>

#include <Eigen/Core>

#include "core/geometry/rigid3.h"

namespace trisense::core {

struct Sim3d {
  double scale = 1.0;
  Rigid3d rigid;  // applied after the scale: x_b = R (s x_a) + t

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const {
    return rigid.rotation * (scale * x) + rigid.translation;
  }
};

// Similarity (with scale) when `with_scale`, else rigid (scale 1). Needs at
// least three points not on a line.
Sim3d AlignUmeyama(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                   bool with_scale);

}  // namespace trisense::core
