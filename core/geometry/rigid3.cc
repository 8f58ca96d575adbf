#include "core/geometry/rigid3.h"

#include <cmath>

namespace trisense::core {

Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double alpha) {
  return Rigid3d(a.rotation.slerp(alpha, b.rotation),
                 (1.0 - alpha) * a.translation + alpha * b.translation);
}

double RotationAngleRad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace trisense::core
