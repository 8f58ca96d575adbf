#include "sim/trajectory/cart_path.h"

#include <algorithm>
#include <cmath>

#include "core/io/check.h"
#include "sim/random/rng.h"

namespace trisense::sim {

namespace {

constexpr double kStepM = 0.002;  // sampling step of the nominal path

// A piece of the nominal path: constant curvature over a length.
struct Piece {
  double length_m;
  double curvature;  // 1/m, positive turns left
  int pass;          // -1 for turn pieces
};

// Random smooth lateral wander: three sinusoids with random wavelengths and
// phases, scaled to the requested rms.
class Wander {
 public:
  Wander(const TrajectoryConfig& c, Rng& rng) {
    const double ratios[3] = {1.0, 0.61, 1.37};
    double power = 0.0;
    for (int i = 0; i < 3; ++i) {
      wavelength_[i] = c.wander_wavelength_m * ratios[i] * rng.Uniform(0.85, 1.15);
      phase_[i] = rng.Uniform(0.0, 2.0 * M_PI);
      amp_[i] = 1.0 / (1.0 + i);
      power += 0.5 * amp_[i] * amp_[i];
    }
    const double scale = c.lateral_wander_m / std::sqrt(power);
    for (double& a : amp_) a *= scale;
  }
  double operator()(double u) const {
    double w = 0.0;
    for (int i = 0; i < 3; ++i)
      w += amp_[i] * std::sin(2.0 * M_PI * u / wavelength_[i] + phase_[i]);
    return w;
  }

 private:
  double wavelength_[3], phase_[3], amp_[3];
};

// The nominal path's pieces: the passes, joined by light-bulb turns: arcs of
// angle a, pi + 2a, a, which shift the track by 4 r cos(a) - 2 r to the left
// of the travel direction (derivation in the README of scenarios/). Passes
// going -x shift the other way in y.
std::vector<Piece> Pieces(const TrajectoryConfig& c) {
  const double pass_length = c.end_x_m - c.start_x_m;
  const double r = c.turn_radius_m;
  std::vector<Piece> pieces;
  for (int p = 0; p < c.passes; ++p) {
    pieces.push_back({pass_length, 0.0, p});
    if (p + 1 == c.passes) break;
    const double shift_left = (p % 2 == 0 ? 1.0 : -1.0) * c.pass_spacing_m;
    const double cos_a = (std::abs(shift_left) + 2.0 * r) / (4.0 * r);
    TS_CHECK(cos_a <= 1.0) << "pass spacing too large for the turn radius";
    const double a = std::acos(cos_a);
    const double side = shift_left >= 0.0 ? 1.0 : -1.0;  // +1: right-left-right
    pieces.push_back({r * a, -side / r, -1});
    pieces.push_back({r * (M_PI + 2.0 * a), side / r, -1});
    pieces.push_back({r * a, -side / r, -1});
  }
  return pieces;
}

// The path sampled every kStepM: each sample's point, the curvature of its
// piece and its pass (-1 in turns).
struct SampledPath {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> curvature;
  std::vector<int> pass_of;
};

// The nominal path integrated piece by piece (exact arc steps), displaced
// laterally by the wander on the straights, tapered to zero over 0.4 m at
// each end of a pass.
SampledPath WanderingPath(const TrajectoryConfig& c, const std::vector<Piece>& pieces,
                          const Wander& wander) {
  SampledPath path;
  Eigen::Vector2d pos(c.start_x_m, c.line_y_m);
  double heading = 0.0;
  double u_total = 0.0;
  const double taper = 0.4;
  for (const Piece& piece : pieces) {
    const int steps = std::max(1, static_cast<int>(std::ceil(piece.length_m / kStepM)));
    const double ds = piece.length_m / steps;
    for (int i = 0; i < steps; ++i) {
      const double along = i * ds;
      double w = 0.0;
      if (piece.pass >= 0) {
        const double edge = std::min(along, piece.length_m - along);
        const double weight = edge >= taper ? 1.0 : 0.5 - 0.5 * std::cos(M_PI * edge / taper);
        w = weight * wander(u_total);
      }
      const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
      path.points.push_back(pos + w * left);
      path.curvature.push_back(piece.curvature);
      path.pass_of.push_back(piece.pass);
      if (piece.curvature == 0.0) {
        pos += ds * Eigen::Vector2d(std::cos(heading), std::sin(heading));
      } else {
        const double dh = piece.curvature * ds;
        const double chord = 2.0 * std::sin(0.5 * dh) / piece.curvature;
        pos += chord * Eigen::Vector2d(std::cos(heading + 0.5 * dh), std::sin(heading + 0.5 * dh));
        heading += dh;
      }
      u_total += ds;
    }
  }
  path.points.push_back(pos);
  path.curvature.push_back(0.0);
  path.pass_of.push_back(c.passes - 1);
  return path;
}

// Unwraps the headings so that interpolation never crosses the +-pi seam.
void UnwrapHeadings(std::vector<PathPoint>& samples) {
  for (size_t i = 1; i < samples.size(); ++i) {
    double dh = samples[i].heading_rad - samples[i - 1].heading_rad;
    while (dh > M_PI) dh -= 2.0 * M_PI;
    while (dh < -M_PI) dh += 2.0 * M_PI;
    samples[i].heading_rad = samples[i - 1].heading_rad + dh;
  }
}

}  // namespace

CartPath::CartPath(const TrajectoryConfig& c, std::uint64_t seed, const DeckSurface* surface) {
  Rng rng(seed, 0, Stream::kTrajectory);
  const Wander wander(c, rng);
  const SampledPath path = WanderingPath(c, Pieces(c), wander);
  const std::vector<Eigen::Vector2d>& points = path.points;

  // True arc length (over the deck's rise too) and heading of the displaced path.
  samples_.resize(points.size());
  double s = 0.0;
  const bool rises = surface && !surface->flat();
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) {
      const double dz = rises ? surface->Height(points[i].x(), points[i].y()) -
                                    surface->Height(points[i - 1].x(), points[i - 1].y())
                              : 0.0;
      s += std::sqrt((points[i] - points[i - 1]).squaredNorm() + dz * dz);
    }
    const size_t a = i == 0 ? 0 : i - 1;
    const size_t b = std::min(points.size() - 1, i + 1);
    const Eigen::Vector2d d = points[b] - points[a];
    PathPoint& pt = samples_[i];
    pt.s_m = s;
    pt.x_m = points[i].x();
    pt.y_m = points[i].y();
    pt.heading_rad = std::atan2(d.y(), d.x());
    pt.curvature_per_m = path.curvature[i];
    pt.pass = path.pass_of[i];
  }
  UnwrapHeadings(samples_);
  int current = -2;
  for (const PathPoint& pt : samples_) {
    if (pt.pass >= 0 && pt.pass != current) pass_intervals_.push_back({pt.s_m, pt.s_m});
    if (pt.pass >= 0) pass_intervals_.back().second = pt.s_m;
    current = pt.pass;
  }
}

PathPoint CartPath::At(double s_m) const {
  if (s_m <= 0.0) return samples_.front();
  if (s_m >= length_m()) return samples_.back();
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), s_m,
                                   [](const PathPoint& p, double s) { return p.s_m < s; });
  const PathPoint& b = *it;
  const PathPoint& a = *(it - 1);
  const double t = (s_m - a.s_m) / std::max(1e-12, b.s_m - a.s_m);
  PathPoint out = t < 0.5 ? a : b;
  out.s_m = s_m;
  out.x_m = a.x_m + t * (b.x_m - a.x_m);
  out.y_m = a.y_m + t * (b.y_m - a.y_m);
  out.heading_rad = a.heading_rad + t * (b.heading_rad - a.heading_rad);
  return out;
}

}  // namespace trisense::sim
