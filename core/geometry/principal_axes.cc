#include "core/geometry/principal_axes.h"

#include <Eigen/SVD>

#include "core/io/check.h"

namespace trisense::core {

PrincipalAxes FitPrincipalAxes(const std::vector<Eigen::Vector3d>& points) {
  TS_CHECK(!points.empty()) << "principal axes of no points";
  PrincipalAxes out;
  for (const Eigen::Vector3d& p : points) out.mean += p / static_cast<double>(points.size());
  Eigen::MatrixXd centred(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i)
    centred.row(static_cast<Eigen::Index>(i)) = (points[i] - out.mean).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullV);
  out.axes = svd.matrixV();
  out.spread.head(svd.singularValues().size()) = svd.singularValues();
  return out;
}

}  // namespace trisense::core
