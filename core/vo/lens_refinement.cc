#include "core/vo/lens_refinement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace trisense::core {

namespace {

// One keyframe's (Axx + Ayy) / 2, by least squares with the points off by more
// than three robust sigmas left out once; false with too few points.
bool KeyframeDome(const Map& map, const Keyframe& kf, int min_points, double* a, double* b) {
  struct Sample {
    double x, y, z;
  };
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
  for (int round = 0; round < 2; ++round) {
    Eigen::Matrix<double, 7, 7> ata = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> atb = Eigen::Matrix<double, 7, 1>::Zero();
    int n = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      if (!use[i]) continue;
      const double r2 = s[i].x * s[i].x + s[i].y * s[i].y;
      Eigen::Matrix<double, 7, 1> row;
      row << 1.0, s[i].x, s[i].y, s[i].x * s[i].x, s[i].x * s[i].y, s[i].y * s[i].y, r2 * r2;
      ata += row * row.transpose();
      atb += row * s[i].z;
      ++n;
    }
    if (n < min_points) return false;
    c = ata.ldlt().solve(atb);
    // Residuals relative to the depth; leave out beyond 3 x 1.4826 x their median.
    std::vector<double> r(s.size());
    for (size_t i = 0; i < s.size(); ++i) {
      const double r2 = s[i].x * s[i].x + s[i].y * s[i].y;
      const double fit = c[0] + c[1] * s[i].x + c[2] * s[i].y + c[3] * s[i].x * s[i].x +
                         c[4] * s[i].x * s[i].y + c[5] * s[i].y * s[i].y + c[6] * r2 * r2;
      r[i] = std::abs(s[i].z - fit);
    }
    std::vector<double> sorted = r;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = 3.0 * 1.4826 * sorted[sorted.size() / 2];
    for (size_t i = 0; i < s.size(); ++i) use[i] = r[i] <= limit;
  }
  if (!(c[0] > 0.0)) return false;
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
  std::nth_element(dev.begin(), dev.begin() + dev.size() / 2, dev.end());
  d.a_se = 1.25 * 1.4826 * dev[dev.size() / 2] / std::sqrt(static_cast<double>(a.size()));
  return d;
}

void Renormalize(Features& features, const CameraModel& camera) {
  for (size_t i = 0; i < features.keypoints.size(); ++i) {
    const cv::Point2f& p = features.keypoints[i].pt;
    features.normalized[i] = camera.PixelToNormalized({p.x, p.y});
  }
}

}  // namespace trisense::core
