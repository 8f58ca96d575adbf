#include "core/plans/gpr_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/stats/order_statistics.h"

namespace trisense::core {

namespace {

constexpr double kC = 0.299792458;  // m/ns
// The top mat's peak of migrated energy stands at least this share of the
// depth window's highest.
constexpr double kTopMatShare = 0.25;
// Half the span of a migrated echo's lobes (a 1.6 GHz wavelet in concrete).
constexpr double kWaveletHalfSpanM = 0.01;

// A scan in the plan: where, which way, its trace.
struct PlanScan {
  int index;  // into the radargram
  Eigen::Vector2d xy;
  double heading;  // direction of travel, radians from +x
  double l_m;
};

bool InPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) +
                    poly[i].x())
      in = !in;
  }
  return in;
}

// A lane's run: indices into the posed scans.
struct Run {
  int first = 0, last = 0;
  double direction = 1.0;
};

// Runs of scans travelling along +x or -x (within 30 degrees), a metre long at least.
std::vector<Run> Lanes(const std::vector<PlanScan>& s) {
  std::vector<Run> out;
  const double along = std::cos(30.0 * M_PI / 180.0);
  int start = -1;
  double dir = 0.0;
  const auto close = [&](int end) {
    if (start >= 0 && std::abs(s[end].l_m - s[start].l_m) >= 1.0) out.push_back({start, end, dir});
    start = -1;
  };
  for (int i = 0; i < static_cast<int>(s.size()); ++i) {
    const double c = std::cos(s[i].heading);
    const double d = c > along ? 1.0 : c < -along ? -1.0 : 0.0;
    if (d == 0.0 || (start >= 0 && d != dir)) close(i - 1);
    if (d != 0.0 && start < 0) {
      start = i;
      dir = d;
    }
  }
  if (start >= 0) close(static_cast<int>(s.size()) - 1);
  return out;
}

// One lane's traces resampled every `step` of encoder travel (nearest scan),
// migrated: image[trace][depth].
std::vector<std::vector<float>> Migrate(const Bscan& b, const std::vector<PlanScan>& s,
                                        const Run& lane, double v, double t_air_ns,
                                        const GprPlanOptions& o, std::vector<int>* traces) {
  traces->clear();
  double next = s[lane.first].l_m;
  for (int i = lane.first; i <= lane.last; ++i) {
    if (s[i].l_m + 1e-9 < next) continue;
    traces->push_back(i);
    next = s[i].l_m + o.trace_step_m;
  }
  const int n = static_cast<int>(traces->size());
  const int nz = static_cast<int>(o.max_depth_m / o.depth_step_m) + 1;
  const int reach = static_cast<int>(o.aperture_m / o.trace_step_m);
  std::vector<std::vector<float>> out(n, std::vector<float>(nz, 0.0f));
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < nz; ++k) {
      const double z = k * o.depth_step_m;
      double sum = 0.0;
      int m = 0;
      for (int d = -reach; d <= reach; ++d) {
        const int j = i + d;
        if (j < 0 || j >= n) continue;
        const double dx = (s[(*traces)[j]].l_m - s[(*traces)[i]].l_m);
        const double t = t_air_ns + 2.0 * std::sqrt(z * z + dx * dx) / v;
        const double f = (t - b.t_first_ns) / b.dt_ns;
        const int a = static_cast<int>(std::floor(f));
        if (a < 0 || a + 1 >= b.samples) continue;
        const int scan = s[(*traces)[j]].index;
        sum += (1.0 - (f - a)) * b.At(scan, a) + (f - a) * b.At(scan, a + 1);
        ++m;
      }
      out[i][k] = m > 0 ? static_cast<float>(sum / m) : 0.0f;
    }
  }
  return out;
}

// The posed scans in the plan frame, with their heading.
std::vector<PlanScan> PosedScans(const std::vector<FusedScan>& scans, const PlanFrame& plan,
                                 int radargram_scans) {
  std::vector<PlanScan> s;
  for (const FusedScan& f : scans) {
    if (!f.scan.posed || f.scan.j < 0 || f.scan.j >= radargram_scans) continue;
    const Rigid3d plan_from_gpr = plan.plan_from_world * f.scan.world_from_gpr;
    const Eigen::Vector3d fwd = plan_from_gpr.rotation * Eigen::Vector3d::UnitX();
    s.push_back(
        {f.scan.j, plan_from_gpr.translation.head<2>(), std::atan2(fwd.y(), fwd.x()), f.scan.l_m});
  }
  return s;
}

// The top mat's depth index: the shallowest peak in 3-15 cm of the energy's
// envelope (the energy summed over a wavelet's span, so that a lobe is no
// peak of its own) that stands a quarter of the window's highest; the
// bottom mat and the slab's base lie deeper. Then the energy's own peak
// within that span.
int TopMatIndex(const std::vector<double>& depth_energy, const GprPlanOptions& o) {
  const int nz = static_cast<int>(depth_energy.size());
  const int k0 = static_cast<int>(0.03 / o.depth_step_m),
            k1 = std::min(nz - 1, static_cast<int>(0.15 / o.depth_step_m));
  const int span = std::max(1, static_cast<int>(std::lround(kWaveletHalfSpanM / o.depth_step_m)));
  std::vector<double> envelope(nz, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int d = -span; d <= span; ++d)
      if (k + d >= 0 && k + d < nz) envelope[k] += depth_energy[k + d];
  double highest = 0.0;
  for (int k = k0; k <= k1; ++k) highest = std::max(highest, envelope[k]);
  int best = k0;
  for (int k = k0; k <= k1; ++k) {
    const bool peak = (k == 0 || envelope[k] >= envelope[k - 1]) &&
                      (k + 1 >= nz || envelope[k] >= envelope[k + 1]);
    if (peak && envelope[k] >= kTopMatShare * highest) {
      best = k;
      break;
    }
  }
  for (int k = std::max(0, best - span), top = best; k <= std::min(nz - 1, top + span); ++k)
    if (depth_energy[k] > depth_energy[best]) best = k;
  return best;
}

// One lane's energy at the top mat: per trace, the mean squared amplitude
// in the window about it, and the depth index of its peak there.
struct MatProfile {
  std::vector<double> energy;
  std::vector<int> at_depth;
};
MatProfile LaneMatProfile(const std::vector<std::vector<float>>& image, int mat, int window) {
  MatProfile p;
  for (const std::vector<float>& trace : image) {
    const int nz = static_cast<int>(trace.size());
    double e = 0.0, peak = -1.0;
    int at = mat;
    for (int k = std::max(0, mat - window); k <= std::min(nz - 1, mat + window); ++k) {
      const double a = std::pow(trace[k], 2);
      e += a;
      if (a > peak) {
        peak = a;
        at = k;
      }
    }
    p.energy.push_back(e / (2 * window + 1));
    p.at_depth.push_back(at);
  }
  return p;
}

// The plan view's cells across the lane at each trace get its energy
// (summed into `sum`, counted in `count`).
void PaintLane(const MatProfile& profile, const std::vector<int>& traces,
               const std::vector<PlanScan>& s, const GprPlanOptions& o, const GprPlan& plan,
               std::vector<float>* sum, std::vector<float>* count) {
  for (size_t i = 0; i < traces.size(); ++i) {
    const PlanScan& ps = s[traces[i]];
    const Eigen::Vector2d along(std::cos(ps.heading), std::sin(ps.heading));
    const Eigen::Vector2d across(-along.y(), along.x());
    for (double a = -o.footprint_half_m; a <= o.footprint_half_m; a += 0.5 * plan.cell_m) {
      for (double t = -0.5 * o.trace_step_m; t <= 0.5 * o.trace_step_m; t += 0.5 * plan.cell_m) {
        const Eigen::Vector2d p = ps.xy + a * across + t * along;
        const int ci = static_cast<int>(std::floor((p.x() - plan.extent.min_x) / plan.cell_m));
        const int cj = static_cast<int>(std::floor((plan.extent.max_y - p.y()) / plan.cell_m));
        if (ci < 0 || cj < 0 || ci >= plan.width || cj >= plan.height) continue;
        const size_t c = static_cast<size_t>(cj) * plan.width + ci;
        (*sum)[c] += static_cast<float>(profile.energy[i]);
        (*count)[c] += 1.0f;
      }
    }
  }
}

// The vertex of the parabola through (-1, a), (0, c), (1, e), within half a
// step; 0 where the three make no maximum.
double ParabolaPeak(double a, double c, double e) {
  const double curve = a - 2 * c + e;
  return curve < 0 ? std::clamp(0.5 * (a - e) / curve, -0.5, 0.5) : 0.0;
}

// Picks along one lane: the peaks of its energy well above its robust
// level, clear of its ends and of `excluded` ground, each placed between
// traces and depth samples by parabolas; then the faint ones dropped.
template <typename Excluded>
std::vector<RebarPick> PickLane(const MatProfile& profile,
                                const std::vector<std::vector<float>>& image,
                                const std::vector<int>& traces, const std::vector<PlanScan>& s,
                                int lane, const GprPlanOptions& o, const Excluded& excluded) {
  const std::vector<double>& e = profile.energy;
  const double med = Median(e);
  std::vector<double> dev;
  for (double p : e) dev.push_back(std::abs(p - med));
  const double threshold = med + o.pick_sigmas * 1.4826 * Median(dev);
  const int gap = std::max(1, static_cast<int>(o.min_pick_spacing_m / o.trace_step_m));
  const double lane_start = s[traces.front()].l_m, lane_end = s[traces.back()].l_m;
  const int n = static_cast<int>(e.size());
  std::vector<RebarPick> picks;
  for (int i = 1; i + 1 < n; ++i) {
    if (e[i] < threshold) continue;
    const double l_m = s[traces[i]].l_m;
    if (l_m < lane_start + o.lane_end_m || l_m > lane_end - o.lane_end_m) continue;
    bool peak = true;
    for (int j = std::max(0, i - gap); j <= std::min(n - 1, i + gap) && peak; ++j)
      peak = j == i || e[j] <= e[i];
    if (!peak) continue;
    const double frac = ParabolaPeak(e[i - 1], e[i], e[i + 1]);
    const PlanScan& p0 = s[traces[i]];
    const PlanScan& p1 = s[traces[frac >= 0 ? i + 1 : i - 1]];
    const Eigen::Vector2d xy = p0.xy + std::abs(frac) * (p1.xy - p0.xy);
    if (excluded(xy)) continue;
    const std::vector<float>& trace = image[i];
    const int k = profile.at_depth[i];
    const double dk = k > 0 && k + 1 < static_cast<int>(trace.size())
                          ? ParabolaPeak(std::pow(trace[k - 1], 2), std::pow(trace[k], 2),
                                         std::pow(trace[k + 1], 2))
                          : 0.0;
    picks.push_back({lane, p0.index, xy, (k + dk) * o.depth_step_m, std::sqrt(e[i])});
  }
  // A faint peak between bars (a side lobe of two near bars, the edge of
  // the aperture) stands above the lane's level but far below the bars
  // about it.
  std::vector<RebarPick> kept;
  for (const RebarPick& p : picks) {
    std::vector<double> near;
    for (const RebarPick& q : picks)
      if ((q.xy - p.xy).norm() <= o.pick_floor_window_m) near.push_back(q.amplitude);
    if (p.amplitude >= o.pick_floor * Median(near)) kept.push_back(p);
  }
  return kept;
}

}  // namespace

GprPlan MakeGprPlan(const Bscan& b, const std::vector<FusedScan>& scans, const PlanFrame& plan,
                    double eps_r, double antenna_height_m, const PlanExtent& extent, double cell_m,
                    const std::vector<std::vector<Eigen::Vector2d>>& exclude,
                    const GprPlanOptions& o) {
  GprPlan out;
  out.extent = extent;
  out.cell_m = cell_m;
  const std::vector<PlanScan> s = PosedScans(scans, plan, b.scans);
  const std::vector<Run> runs = Lanes(s);
  for (const Run& r : runs) out.lanes.push_back({s[r.first].index, s[r.last].index, r.direction});
  const double v = kC / std::sqrt(std::max(1.0, eps_r));
  const double t_air = 2.0 * antenna_height_m / kC;
  const int nz = static_cast<int>(o.max_depth_m / o.depth_step_m) + 1;
  const auto excluded = [&](const Eigen::Vector2d& p) {
    for (const auto& poly : exclude)
      if (InPolygon(poly, p)) return true;
    return false;
  };
  // Each lane migrated; the energy per depth over all traces clear of plates.
  std::vector<std::vector<std::vector<float>>> images;
  std::vector<std::vector<int>> lane_traces;
  std::vector<double> depth_energy(nz, 0.0);
  for (const Run& lane : runs) {
    std::vector<int> traces;
    images.push_back(Migrate(b, s, lane, v, t_air, o, &traces));
    lane_traces.push_back(traces);
    for (size_t i = 0; i < traces.size(); ++i) {
      if (excluded(s[traces[i]].xy)) continue;
      for (int k = 0; k < nz; ++k) depth_energy[k] += std::pow(images.back()[i][k], 2);
    }
  }
  const int mat = TopMatIndex(depth_energy, o);
  out.top_mat_depth_m = mat * o.depth_step_m;
  const int window = std::max(1, static_cast<int>(std::lround(o.mat_window_m / o.depth_step_m)));
  // The plan view's grid, each lane painted over it, and its picks.
  out.width = std::max(1, static_cast<int>(std::ceil((extent.max_x - extent.min_x) / cell_m)));
  out.height = std::max(1, static_cast<int>(std::ceil((extent.max_y - extent.min_y) / cell_m)));
  std::vector<float> sum(static_cast<size_t>(out.width) * out.height, 0.0f);
  std::vector<float> count(sum.size(), 0.0f);
  for (size_t l = 0; l < out.lanes.size(); ++l) {
    if (lane_traces[l].empty()) continue;
    const MatProfile profile = LaneMatProfile(images[l], mat, window);
    PaintLane(profile, lane_traces[l], s, o, out, &sum, &count);
    for (const RebarPick& p :
         PickLane(profile, images[l], lane_traces[l], s, static_cast<int>(l), o, excluded))
      out.picks.push_back(p);
  }
  out.energy.resize(sum.size());
  for (size_t c = 0; c < sum.size(); ++c)
    out.energy[c] = count[c] > 0 ? sum[c] / count[c] : std::numeric_limits<float>::quiet_NaN();
  return out;
}

}  // namespace trisense::core
