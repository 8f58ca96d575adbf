#include "sim/surface/deck_surface.h"

#include <algorithm>
#include <cmath>

#include "sim/random/rng.h"

namespace trisense::sim {

namespace {

// Grid lines at `step` over [a, b], plus `extra` (crown line, joints; the
// ends kept), sorted and without near duplicates.
std::vector<double> GridLines(double a, double b, double step, std::vector<double> extra) {
  for (double t = a; t < b; t += step) extra.push_back(t);
  extra.push_back(b);
  std::sort(extra.begin(), extra.end());
  std::vector<double> out;
  for (double t : extra) {
    if (t < a || t > b) continue;
    if (out.empty() || t - out.back() > 1e-6) out.push_back(t);
  }
  return out;
}

}  // namespace

void DeckSurface::Mesh(double x0, double x1, double y0, double y1,
                       std::vector<Eigen::Vector3f>* vertices,
                       std::vector<Eigen::Vector3i>* triangles) const {
  const DeckConfig& d = deck_;
  const DeckSurface& surface = *this;
  constexpr double kCellM = 0.05, kFarM = 2.0, kJointM = 1e-4;
  std::vector<double> xs_extra = {0.0, d.length_m}, ys_extra = {-0.5 * d.width_m, 0.5 * d.width_m};
  for (double xj : surface.joint_x()) {
    xs_extra.push_back(xj - kJointM);
    xs_extra.push_back(xj + kJointM);
  }
  ys_extra.push_back(d.crown_y_m);
  std::vector<double> xs = GridLines(0.0, d.length_m, kCellM, xs_extra);
  for (double x : GridLines(x0, 0.0, kFarM, {})) xs.push_back(x);
  for (double x : GridLines(d.length_m, x1, kFarM, {})) xs.push_back(x);
  std::vector<double> ys = GridLines(-0.5 * d.width_m, 0.5 * d.width_m, kCellM, ys_extra);
  for (double y : GridLines(y0, -0.5 * d.width_m, kFarM, {d.crown_y_m})) ys.push_back(y);
  for (double y : GridLines(0.5 * d.width_m, y1, kFarM, {d.crown_y_m})) ys.push_back(y);
  xs = GridLines(x0, x1, 1e9, xs);
  ys = GridLines(y0, y1, 1e9, ys);
  const int nx = static_cast<int>(xs.size()), ny = static_cast<int>(ys.size());
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      vertices->emplace_back(static_cast<float>(xs[i]), static_cast<float>(ys[j]),
                             static_cast<float>(surface.Height(xs[i], ys[j])));
    }
  }
  for (int i = 0; i + 1 < nx; ++i) {
    for (int j = 0; j + 1 < ny; ++j) {
      const int a = i * ny + j, b = (i + 1) * ny + j, c = (i + 1) * ny + j + 1, e = i * ny + j + 1;
      triangles->push_back({a, b, c});
      triangles->push_back({a, c, e});
    }
  }
}

DeckSurface::DeckSurface(const DeckConfig& deck, std::uint64_t seed) : deck_(deck) {
  if (deck.joint_step_m > 0.0 && deck.texture.joint_spacing_m > 0.0) {
    // Its own draws (stream 4 of the texture's), so the texture stays as it was.
    Rng rng(seed, 4, Stream::kTexture);
    for (double x = deck.texture.joint_spacing_m; x < deck.length_m - 1e-9;
         x += deck.texture.joint_spacing_m) {
      joint_x_.push_back(x);
      joint_step_.push_back(rng.Normal(0.0, deck.joint_step_m));
    }
  }
  flat_ = deck.cross_slope == 0.0 && deck.grade == 0.0 && deck.vertical_curve_m == 0.0 &&
          joint_x_.empty();
}

DeckSurface::DeckSurface(const DeckConfig& deck, std::vector<double> joint_x,
                         std::vector<double> joint_step)
    : deck_(deck), joint_x_(std::move(joint_x)), joint_step_(std::move(joint_step)) {
  flat_ = deck.cross_slope == 0.0 && deck.grade == 0.0 && deck.vertical_curve_m == 0.0 &&
          joint_x_.empty();
}

double DeckSurface::Height(double x, double y) const {
  if (flat_) return 0.0;
  double z = -deck_.cross_slope * std::abs(y - deck_.crown_y_m) + deck_.grade * x;
  if (deck_.vertical_curve_m != 0.0) {
    const double d = x - 0.5 * deck_.length_m;
    z -= d * d / (2.0 * deck_.vertical_curve_m);
  }
  for (size_t j = 0; j < joint_x_.size() && joint_x_[j] <= x; ++j) z += joint_step_[j];
  return z;
}

Eigen::Vector3d DeckSurface::Normal(double x, double y) const {
  if (flat_) return Eigen::Vector3d::UnitZ();
  const double side = y > deck_.crown_y_m ? 1.0 : y < deck_.crown_y_m ? -1.0 : 0.0;
  double dzdx = deck_.grade;
  if (deck_.vertical_curve_m != 0.0) dzdx -= (x - 0.5 * deck_.length_m) / deck_.vertical_curve_m;
  const double dzdy = -deck_.cross_slope * side;
  return Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized();
}

}  // namespace trisense::sim
