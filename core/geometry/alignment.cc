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

std::optional<Sim3d> AlignUmeyamaRansac(const std::vector<Eigen::Vector3d>& a,
                                        const std::vector<Eigen::Vector3d>& b, double tolerance,
                                        int samples) {
  const size_t n = a.size();
  if (n < 3 || b.size() != n) return std::nullopt;
  std::uint64_t state = 0x9e3779b97f4a7c15ull;  // a fixed sequence: the same sample each run
  const auto next = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<size_t>((state >> 33) % n);
  };
  std::vector<char> best_in;
  size_t best_count = 0;
  const auto inliers = [&](const Sim3d& s, std::vector<char>* in) {
    size_t count = 0;
    in->assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
      (*in)[i] = (s * a[i] - b[i]).norm() <= tolerance;
      count += (*in)[i];
    }
    return count;
  };
  std::vector<char> in;
  for (int k = 0; k < samples; ++k) {
    const size_t i = next(), j = next(), l = next();
    if (i == j || j == l || i == l) continue;
    const Eigen::Vector3d u = a[j] - a[i], v = a[l] - a[i];
    if (u.cross(v).norm() < 1e-12 * (u.squaredNorm() + v.squaredNorm())) continue;  // on a line
    const Sim3d s = AlignUmeyama({a[i], a[j], a[l]}, {b[i], b[j], b[l]}, true);
    const size_t count = inliers(s, &in);
    if (count > best_count) {
      best_count = count;
      best_in = in;
    }
  }
  if (best_count < 3 || 2 * best_count < n) return std::nullopt;
  std::vector<Eigen::Vector3d> ai, bi;
  for (size_t i = 0; i < n; ++i) {
    if (!best_in[i]) continue;
    ai.push_back(a[i]);
    bi.push_back(b[i]);
  }
  return AlignUmeyama(ai, bi, true);
}

}  // namespace trisense::core
