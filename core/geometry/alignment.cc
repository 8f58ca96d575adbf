#include "core/geometry/alignment.h"

#include <Eigen/Geometry>

#include "core/io/check.h"

namespace trisense::core {

Sim3d AlignUmeyama(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                   bool with_scale) {
  TS_CHECK(a.size() == b.size() && a.size() >= 3) << "alignment needs three or more point pairs";
  Eigen::Matrix3Xd src(3, a.size()), dst(3, b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = a[i];
    dst.col(static_cast<Eigen::Index>(i)) = b[i];
  }
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, with_scale);
  Sim3d out;
  out.scale = with_scale ? t.block<3, 1>(0, 0).norm() : 1.0;
  const Eigen::Matrix3d r = t.block<3, 3>(0, 0) / out.scale;
  out.rigid = Rigid3d(r, t.block<3, 1>(0, 3));
  return out;
}

}  // namespace trisense::core
