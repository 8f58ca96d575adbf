#pragma once
// Least-squares alignment of corresponding 3D points (Umeyama 1991): the
// similarity or rigid transform b_from_a minimising sum |b_i - T a_i|^2
// (Eigen::umeyama, as a Sim3d).

#include <optional>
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

// The similarity b_from_a of the largest set of pairs it maps to within
// `tolerance` (minimal samples of three pairs, drawn by a fixed sequence so
// the result is the same run to run), refitted to them; nullopt when no
// sample explains at least half the pairs.
std::optional<Sim3d> AlignUmeyamaRansac(const std::vector<Eigen::Vector3d>& a,
                                        const std::vector<Eigen::Vector3d>& b, double tolerance,
                                        int samples = 200);

}  // namespace trisense::core
