#include "core/geometry/triangulation.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace trisense::core {

std::optional<Eigen::Vector3d> TriangulateDlt(const std::vector<ViewRay>& views) {
  if (views.size() < 2) return std::nullopt;
  Eigen::MatrixXd a(2 * views.size(), 4);
  for (size_t i = 0; i < views.size(); ++i) {
    Eigen::Matrix<double, 3, 4> p;
    p.leftCols<3>() = views[i].cam_from_world.RotationMatrix();
    p.col(3) = views[i].cam_from_world.translation;
    a.row(2 * i) = views[i].normalized.x() * p.row(2) - p.row(0);
    a.row(2 * i + 1) = views[i].normalized.y() * p.row(2) - p.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return std::nullopt;
  return Eigen::Vector3d(h.head<3>() / h(3));
}

double MaxParallaxRad(const std::vector<ViewRay>& views, const Eigen::Vector3d& x) {
  double best = 0.0;
  for (size_t i = 0; i < views.size(); ++i) {
    const Eigen::Vector3d ci = views[i].cam_from_world.Inverse().translation;
    for (size_t j = i + 1; j < views.size(); ++j) {
      const Eigen::Vector3d cj = views[j].cam_from_world.Inverse().translation;
      const double c = (x - ci).normalized().dot((x - cj).normalized());
      best = std::max(best, std::acos(std::clamp(c, -1.0, 1.0)));
    }
  }
  return best;
}

}  // namespace trisense::core
