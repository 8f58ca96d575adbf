#include "core/geometry/rigid3.h"

#include <cmath>

namespace trisense::core {

Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double alpha) {
  return Rigid3d(a.rotation.slerp(alpha, b.rotation),
                 (1.0 - alpha) * a.translation + alpha * b.translation);
}

Rigid3d ExtrapolateConstantVelocity(const Rigid3d& cam_from_world0, double t0,
                                    const Rigid3d& cam_from_world1, double t1, double t) {
  if (t1 <= t0) return cam_from_world1;
  const Rigid3d motion = cam_from_world1 * cam_from_world0.Inverse();
  return Interpolate(Rigid3d(), motion, (t - t1) / (t1 - t0)) * cam_from_world1;
}

double RotationAngleRad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace trisense::core
