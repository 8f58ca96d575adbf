#include "core/plans/height_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/stats/order_statistics.h"

namespace trisense::core {

namespace {

// A cell needs this many points for its own median.
constexpr int kMinPointsPerCell = 3;

}  // namespace

HeightField::HeightField(const std::vector<Eigen::Vector3d>& points, const PlanExtent& extent,
                         double cell_m)
    : extent_(extent), cell_(cell_m) {
  nx_ = std::max(1, static_cast<int>(std::ceil((extent.max_x - extent.min_x) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((extent.max_y - extent.min_y) / cell_)));
  std::vector<std::vector<double>> in(static_cast<size_t>(nx_) * ny_);
  for (const Eigen::Vector3d& p : points) {
    const int i = static_cast<int>(std::floor((p.x() - extent.min_x) / cell_));
    const int j = static_cast<int>(std::floor((p.y() - extent.min_y) / cell_));
    if (i >= 0 && j >= 0 && i < nx_ && j < ny_)
      in[static_cast<size_t>(j) * nx_ + i].push_back(p.z());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  z_.assign(in.size(), nan);
  for (size_t c = 0; c < in.size(); ++c) {
    if (static_cast<int>(in[c].size()) < kMinPointsPerCell) continue;
    z_[c] = Median(std::move(in[c]));
    any_ = true;
  }
  if (!any_) return;
  // Holes from the mean of their filled neighbours, ring by ring.
  for (bool holes = true; holes;) {
    holes = false;
    std::vector<double> next = z_;
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        if (!std::isnan(z_[static_cast<size_t>(j) * nx_ + i])) continue;
        double sum = 0.0;
        int n = 0;
        for (int dj = -1; dj <= 1; ++dj) {
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
            const double v = z_[static_cast<size_t>(b) * nx_ + a];
            if (!std::isnan(v)) {
              sum += v;
              ++n;
            }
          }
        }
        if (n > 0) {
          next[static_cast<size_t>(j) * nx_ + i] = sum / n;
        } else {
          holes = true;
        }
      }
    }
    z_.swap(next);
  }
}

double HeightField::At(double x, double y) const {
  if (!any_) return 0.0;
  const double u = std::clamp((x - extent_.min_x) / cell_ - 0.5, 0.0, nx_ - 1.0);
  const double v = std::clamp((y - extent_.min_y) / cell_ - 0.5, 0.0, ny_ - 1.0);
  const int i = std::min(static_cast<int>(u), nx_ - 2 < 0 ? 0 : nx_ - 2);
  const int j = std::min(static_cast<int>(v), ny_ - 2 < 0 ? 0 : ny_ - 2);
  const int i1 = std::min(i + 1, nx_ - 1), j1 = std::min(j + 1, ny_ - 1);
  const double a = u - i, b = v - j;
  const auto z = [&](int ii, int jj) { return z_[static_cast<size_t>(jj) * nx_ + ii]; };
  return (1 - a) * (1 - b) * z(i, j) + a * (1 - b) * z(i1, j) + (1 - a) * b * z(i, j1) +
         a * b * z(i1, j1);
}

}  // namespace trisense::core
