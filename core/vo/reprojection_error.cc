#include "core/vo/reprojection_error.h"

#include <Eigen/Geometry>

namespace trisense::core {

bool ReprojectionError::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> t(parameters[0] + 4);
  const Eigen::Map<const Eigen::Vector3d> x(parameters[1]);
  const Eigen::Vector3d v = q.vec();
  const double w = q.w();
  const Eigen::Vector3d vx = v.cross(x);
  const Eigen::Vector3d p = x + 2.0 * w * vx + 2.0 * v.cross(vx) + t;
  if (std::abs(p.z()) < 1e-12) return false;
  const double iz = 1.0 / p.z();
  residuals[0] = scale_x_ * (observed_.x() - p.x() * iz);
  residuals[1] = scale_y_ * (observed_.y() - p.y() * iz);
  if (jacobians == nullptr) return true;
  Eigen::Matrix<double, 2, 3> dr_dp;
  dr_dp << -scale_x_ * iz, 0.0, scale_x_ * p.x() * iz * iz,  //
      0.0, -scale_y_ * iz, scale_y_ * p.y() * iz * iz;
  if (jacobians[0]) {
    Eigen::Matrix3d skew_x;
    skew_x << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
    Eigen::Matrix<double, 3, 4> dp_dq;
    dp_dq.leftCols<3>() = -2.0 * w * skew_x + 2.0 * (v.dot(x) * Eigen::Matrix3d::Identity() +
                                                     v * x.transpose() - 2.0 * x * v.transpose());
    dp_dq.col(3) = 2.0 * vx;
    Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>> j(jacobians[0]);
    j.leftCols<4>() = dr_dp * dp_dq;
    j.rightCols<3>() = dr_dp;
  }
  if (jacobians[1]) {
    // dp/dX of Eigen's formula for the (possibly unnormalised) q it is given.
    Eigen::Matrix3d dp_dx = Eigen::Matrix3d::Identity();
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(c);
      const Eigen::Vector3d ve = v.cross(e);
      dp_dx.col(c) = e + 2.0 * w * ve + 2.0 * v.cross(ve);
    }
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> j(jacobians[1]);
    j = dr_dp * dp_dx;
  }
  return true;
}

}  // namespace trisense::core
