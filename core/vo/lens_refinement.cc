#include "core/vo/lens_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "core/stats/order_statistics.h"

namespace trisense::core {

namespace {

struct Sample {
  double x, y, z;
};

// The depth model's terms at a point: 1, x, y, x^2, x y, y^2, r^4, and a
// ridge |x - ridge_x| when `ridge` (a crown line along the direction of travel).
template <int N>
Eigen::Matrix<double, N, 1> Terms(const Sample& p, double ridge_x) {
  const double r2 = p.x * p.x + p.y * p.y;
  Eigen::Matrix<double, N, 1> row;
  if constexpr (N == 7) {
    row << 1.0, p.x, p.y, p.x * p.x, p.x * p.y, p.y * p.y, r2 * r2;
  } else {
    row << 1.0, p.x, p.y, p.x * p.x, p.x * p.y, p.y * p.y, r2 * r2, std::abs(p.x - ridge_x);
  }
  return row;
}

// Least squares of the samples in `use` on the terms; the sum of squared residuals in *rss.
template <int N>
Eigen::Matrix<double, N, 1> Fit(const std::vector<Sample>& s, const std::vector<char>& use,
                                double ridge_x, double* rss, int* n) {
  Eigen::Matrix<double, N, N> ata = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> atb = Eigen::Matrix<double, N, 1>::Zero();
  *n = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Matrix<double, N, 1> row = Terms<N>(s[i], ridge_x);
    ata += row * row.transpose();
    atb += row * s[i].z;
    ++*n;
  }
  const Eigen::Matrix<double, N, 1> c = ata.ldlt().solve(atb);
  *rss = 0.0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (use[i]) *rss += std::pow(s[i].z - Terms<N>(s[i], ridge_x).dot(c), 2);
  }
  return c;
}

// A crown line in the view (two planes meeting under the camera) reads as a
// dome several times a calibration's error: where a ridge along the
// direction of travel explains a view's depth far better (F > kRidgeF), the
// ridge's kink is fitted with the rest.
constexpr double kRidgeF = 16.0;

// One keyframe's Ayy, (Axx + Ayy) / 2 and B, by least squares with the points
// off by more than three robust sigmas left out once; false with too few
// points.
bool KeyframeDome(const Map& map, const Keyframe& kf, int min_points, double* a, double* b) {
  std::vector<Sample> s;
  for (size_t kp = 0; kp < kf.point_of.size(); ++kp) {
    const int id = kf.point_of[kp];
    if (id < 0 || map.points()[id].bad) continue;
    if (!kf.features.off_surface.empty() && kf.features.off_surface[kp]) continue;
    const Eigen::Vector3d c = kf.cam_from_world * map.points()[id].xyz;
    if (c.z() <= 0.0) continue;
    s.push_back({c.x() / c.z(), c.y() / c.z(), c.z()});
  }
  if (static_cast<int>(s.size()) < min_points) return false;
  std::vector<char> use(s.size(), 1);
  Eigen::Matrix<double, 7, 1> c = Eigen::Matrix<double, 7, 1>::Zero();
  double rss = 0.0;
  int n = 0;
  for (int round = 0; round < 2; ++round) {
    c = Fit<7>(s, use, 0.0, &rss, &n);
    if (n < min_points) return false;
    // Residuals; leave out beyond 3 x 1.4826 x their median.
    std::vector<double> r(s.size());
    for (size_t i = 0; i < s.size(); ++i) r[i] = std::abs(s[i].z - Terms<7>(s[i], 0.0).dot(c));
    const double limit = 3.0 * 1.4826 * Median(r);
    for (size_t i = 0; i < s.size(); ++i) use[i] = r[i] <= limit;
  }
  c = Fit<7>(s, use, 0.0, &rss, &n);
  if (n < min_points || !(c[0] > 0.0)) return false;
  // The ridge that explains the view best, if one explains it far better:
  // its kink taken out of the fit, the rest of the surface's shape stays.
  double best_rss = rss, best_ridge = 0.0;
  for (double ridge = -0.6; ridge <= 0.6 + 1e-9; ridge += 0.05) {
    double rss_ridge = 0.0;
    int m = 0;
    Fit<8>(s, use, ridge, &rss_ridge, &m);
    if (rss_ridge < best_rss) {
      best_rss = rss_ridge;
      best_ridge = ridge;
    }
  }
  if (best_rss > 0.0 && (rss - best_rss) / (best_rss / (n - 8)) > kRidgeF) {
    const Eigen::Matrix<double, 8, 1> k = Fit<8>(s, use, best_ridge, &rss, &n);
    if (!(k[0] > 0.0)) return false;
    *a = 0.5 * (k[3] + k[5]) / k[0];
    *b = k[6] / k[0];
    return std::isfinite(*a) && std::isfinite(*b);
  }
  *a = 0.5 * (c[3] + c[5]) / c[0];
  *b = c[6] / c[0];
  return std::isfinite(*a) && std::isfinite(*b);
}

}  // namespace

DomeCurvature MeasureDome(const Map& map, int min_points) {
  std::vector<double> a, b;
  for (const Keyframe& kf : map.keyframes()) {
    double ak = 0.0, bk = 0.0;
    if (!KeyframeDome(map, kf, min_points, &ak, &bk)) continue;
    a.push_back(ak);
    b.push_back(bk);
  }
  DomeCurvature d;
  d.keyframes = static_cast<int>(a.size());
  if (a.empty()) return d;
  std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
  std::nth_element(b.begin(), b.begin() + b.size() / 2, b.end());
  d.a = a[a.size() / 2];
  d.b = b[b.size() / 2];
  // The median's standard error: 1.25 x the robust sigma / sqrt(n).
  std::vector<double> dev;
  for (double x : a) dev.push_back(std::abs(x - d.a));
  d.a_se = 1.25 * 1.4826 * Median(dev) / std::sqrt(static_cast<double>(a.size()));
  return d;
}

void Renormalize(Features& features, const CameraModel& camera) {
  for (size_t i = 0; i < features.keypoints.size(); ++i) {
    const cv::Point2f& p = features.keypoints[i].pt;
    features.normalized[i] = camera.PixelToNormalized({p.x, p.y});
  }
}

}  // namespace trisense::core
