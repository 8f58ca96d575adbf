#include "core/geometry/alignment.h"

#include <Eigen/SVD>

#include "core/io/check.h"

namespace trisense::core {

Sim3d AlignUmeyama(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                   bool with_scale) {
  TS_CHECK(a.size() == b.size() && a.size() >= 3) << "alignment needs three or more point pairs";
  const double n = static_cast<double>(a.size());
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var_a = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    cov += (b[i] - mb) * (a[i] - ma).transpose();
    var_a += (a[i] - ma).squaredNorm();
  }
  cov /= n;
  var_a /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2, 2) = -1.0;
  const Eigen::Matrix3d r = svd.matrixU() * s * svd.matrixV().transpose();
  Sim3d out;
  out.scale = with_scale ? (svd.singularValues().asDiagonal() * s).trace() / var_a : 1.0;
  out.rigid = Rigid3d(r, mb - out.scale * r * ma);
  return out;
}

}  // namespace trisense::core
