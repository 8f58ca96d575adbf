#pragma once
// A rigid-body transform b_from_a: x_in_b = b_from_a * x_in_a.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace trisense::core {

struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& r, const Eigen::Vector3d& t)
      : rotation(r.normalized()), translation(t) {}
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t)
      : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_in_a) const {
    return rotation * x_in_a + translation;
  }
  Rigid3d operator*(const Rigid3d& a_from_c) const {
    return Rigid3d(rotation * a_from_c.rotation, rotation * a_from_c.translation + translation);
  }
  Rigid3d Inverse() const {
    const Eigen::Quaterniond inv = rotation.conjugate();
    return Rigid3d(inv, -(inv * translation));
  }
  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix4d Matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = RotationMatrix();
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
};

// The cross-product matrix: Skew(v) * x = v.cross(x).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Pose at fraction `alpha` in [0, 1] between two poses: slerp of the rotation,
// linear interpolation of the translation.
Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double alpha);

// The pose at time t by constant velocity from two earlier poses (times
// t0 < t1): the motion from the first to the second, scaled to the time
// since the second. Time, not frame count: a dropped frame leaves twice the
// motion between consecutive frames. t0 >= t1 returns the second pose.
Rigid3d ExtrapolateConstantVelocity(const Rigid3d& cam_from_world0, double t0,
                                    const Rigid3d& cam_from_world1, double t1, double t);

// Angle of the rotation between two orientations, in radians.
double RotationAngleRad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace trisense::core
