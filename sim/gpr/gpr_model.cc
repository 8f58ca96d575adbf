#include "sim/gpr/gpr_model.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/io/check.h"
#include "sim/random/normal_table.h"
#include "sim/random/rng.h"

namespace trisense::sim {

namespace {

constexpr double kVacuumImpedanceOhm = 376.730313668;
constexpr int kRickerOversampling = 16;
constexpr double kBeamHalfWidthM = 0.6;    // bars further away than this are not traced
constexpr double kClutterReachM = 0.3;     // scatterers further away than this are not traced
constexpr double kClutterRadiusM = 0.008;  // a scatterer echoes like a bar of this radius
// Ringing: a sine at the centre frequency, from half a period after the direct
// wave, rising over half a period and decaying with this many periods.
constexpr double kRingingDecayPeriods = 3.0;

// Low-loss attenuation: alpha = sigma * eta0 / (2 n), nepers per metre.
double Attenuation(double conductivity, double n) {
  return conductivity * kVacuumImpedanceOhm / (2.0 * n);
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

GprModel::GprModel(const GprConfig& gpr, const World& world, const GprCalibration& calibration)
    : gpr_(gpr), world_(world), cal_(calibration) {
  dt_ns_ = gpr.range_ns / gpr.samples;
  const double eps_r = world.deck().eps_r;
  const double radius_m = kSpeedOfLightMPerNs / gpr.center_freq_ghz / std::sqrt(eps_r) / 4.0 +
                          gpr.antenna_height_m / std::sqrt(eps_r + 1.0);
  sigma_m_ = cal_.footprint_per_radius * radius_m;
  grow_m_ = cal_.edge_growth_per_offset * gpr.tx_rx_offset_m;
  // Ricker: (1 - 2 (pi f tau)^2) exp(-(pi f tau)^2); negligible beyond 1.3 / f.
  ricker_half_ns_ = 1.3 / gpr.center_freq_ghz;
  ricker_step_ns_ = dt_ns_ / kRickerOversampling;
  const int half = static_cast<int>(std::ceil(ricker_half_ns_ / ricker_step_ns_));
  ricker_.resize(2 * half + 2);
  for (int i = 0; i < static_cast<int>(ricker_.size()); ++i) {
    const double tau = (i - half) * ricker_step_ns_;
    const double a = M_PI * gpr.center_freq_ghz * tau;
    ricker_[i] = static_cast<float>((1.0 - 2.0 * a * a) * std::exp(-a * a));
  }
  if (gpr.ringing > 0.0) {
    const double f = gpr.center_freq_ghz;
    const double start = gpr.time_zero_ns + 0.5 / f;
    ringing_.assign(gpr.samples, 0.0f);
    for (int k = 0; k < gpr.samples; ++k) {
      const double t = k * dt_ns_ - start;
      if (t <= 0.0) continue;
      const double rise = std::min(1.0, t * 2.0 * f);
      ringing_[k] = static_cast<float>(
          gpr.ringing * cal_.direct_amplitude * rise * rise * (3.0 - 2.0 * rise) *
          std::exp(-t * f / kRingingDecayPeriods) * std::sin(2.0 * M_PI * f * t));
    }
  }
}

void GprModel::AddWavelet(double t_ns, double amplitude, std::span<float> out) const {
  const int n = static_cast<int>(out.size());
  const int first = std::max(0, static_cast<int>(std::ceil((t_ns - ricker_half_ns_) / dt_ns_)));
  const int last = std::min(n - 1, static_cast<int>(std::floor((t_ns + ricker_half_ns_) / dt_ns_)));
  const int half = (static_cast<int>(ricker_.size()) - 2) / 2;
  for (int k = first; k <= last; ++k) {
    const double f = (k * dt_ns_ - t_ns) / ricker_step_ns_ + half;
    const int i = static_cast<int>(f);
    if (i < 0 || i + 1 >= static_cast<int>(ricker_.size())) continue;
    const double a = f - i;
    out[k] += static_cast<float>(amplitude * ((1.0 - a) * ricker_[i] + a * ricker_[i + 1]));
  }
}

double GprModel::PlateShare(const Eigen::Vector2d& xy) const {
  double share = 0.0;
  for (const Plate& p : world_.plates()) {
    const Eigen::Vector2d uv = p.ToPlate(xy);
    const double hu = 0.5 * p.length_m + grow_m_;
    const double hv = 0.5 * p.width_m + grow_m_;
    if (std::abs(uv.x()) > hu + 5 * sigma_m_ || std::abs(uv.y()) > hv + 5 * sigma_m_) continue;
    share += (NormalCdf((hu - uv.x()) / sigma_m_) - NormalCdf((-hu - uv.x()) / sigma_m_)) *
             (NormalCdf((hv - uv.y()) / sigma_m_) - NormalCdf((-hv - uv.y()) / sigma_m_));
  }
  return std::min(1.0, share);
}

void GprModel::Trace(const AntennaPose& pose, std::span<float> out) const {
  TS_CHECK(static_cast<int>(out.size()) == gpr_.samples);
  std::fill(out.begin(), out.end(), 0.0f);
  const double t0 = gpr_.time_zero_ns;
  const double h = gpr_.antenna_height_m;
  const double c = kSpeedOfLightMPerNs;
  // The concrete under the antenna (its permittivity varies along the deck).
  const double n = std::sqrt(world_.EpsR(pose.xy_m.x()));
  const double alpha_np_m = Attenuation(world_.deck().conductivity_s_per_m, n);
  const double v = c / n;
  const double gain = cal_.reflection_gain;
  // Spreading: amplitude falls as r0 / (r0 + range), r0 a tenth of a wavelength.
  const double r0 = 0.1 * c / gpr_.center_freq_ghz;
  const auto spread = [&](double range_m) { return r0 / (r0 + range_m); };

  AddWavelet(t0, cal_.direct_amplitude, out);
  const double share = PlateShare(pose.xy_m);
  const double r_surface = (1.0 - n) / (1.0 + n);
  AddWavelet(t0 + 2.0 * h / c, (1.0 - share) * gain * r_surface * spread(h), out);
  if (share > 0.0) {
    // Plates in reach all have their own thickness; use the thickest nearby.
    double thickness = 0.0;
    for (const Plate& p : world_.plates()) {
      if ((p.ToPlate(pose.xy_m).cwiseAbs() - Eigen::Vector2d(0.5 * p.length_m, 0.5 * p.width_m))
              .maxCoeff() < 5 * sigma_m_ + grow_m_) {
        thickness = std::max(thickness, p.thickness_m);
      }
    }
    const double above = std::max(0.0, h - thickness);
    AddWavelet(t0 + 2.0 * above / c, -share * gain * spread(above), out);
  }
  const double shadow = 1.0 - (1.0 - cal_.shadow_leak) * share;
  const double surface_s = t0 + 2.0 * h / c;
  // The antenna's field lies across the direction of travel.
  const Eigen::Vector2d field(-std::sin(pose.heading_rad), std::cos(pose.heading_rad));
  for (const RebarBar& bar : world_.rebar()) {
    const double x = bar.along_x ? pose.xy_m.y() - bar.offset_m : pose.xy_m.x() - bar.offset_m;
    if (std::abs(x) > kBeamHalfWidthM) continue;
    const double d = bar.top_depth_m;
    const double range = std::sqrt(d * d + x * x);
    const double cos_theta = d / range;
    const Eigen::Vector2d axis = bar.along_x ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1);
    const double coupling = 0.15 + 0.85 * std::pow(axis.dot(field), 2);
    // A thin cylinder returns about sqrt(radius / range) of a plane's echo.
    const double strength = std::sqrt(0.5 * bar.diameter_m / (0.5 * bar.diameter_m + range));
    const double amplitude = -gain * strength * coupling * cos_theta * cos_theta *
                             spread(h + range) * std::exp(-2.0 * alpha_np_m * range) * shadow;
    AddWavelet(surface_s + 2.0 * range / v, amplitude, out);
  }
  // Clutter: point scatterers, each echoing like a short piece of bar.
  const std::vector<Scatterer>& scatterers = world_.scatterers();
  auto it = std::lower_bound(scatterers.begin(), scatterers.end(), pose.xy_m.x() - kClutterReachM,
                             [](const Scatterer& sc, double x) { return sc.xy_m.x() < x; });
  for (; it != scatterers.end() && it->xy_m.x() <= pose.xy_m.x() + kClutterReachM; ++it) {
    const Eigen::Vector2d offset = it->xy_m - pose.xy_m;
    if (offset.squaredNorm() > kClutterReachM * kClutterReachM) continue;
    const double range = std::sqrt(it->depth_m * it->depth_m + offset.squaredNorm());
    const double cos_theta = it->depth_m / range;
    const double strength = std::sqrt(kClutterRadiusM / (kClutterRadiusM + range));
    AddWavelet(surface_s + 2.0 * range / v,
               -gain * it->strength * strength * cos_theta * cos_theta * spread(h + range) *
                   std::exp(-2.0 * alpha_np_m * range) * shadow,
               out);
  }
  const double depth = world_.deck().slab_thickness_m;
  const double r_bottom = (n - 1.0) / (n + 1.0);
  AddWavelet(surface_s + 2.0 * depth / v,
             gain * r_bottom * spread(h + depth) * std::exp(-2.0 * alpha_np_m * depth) * shadow,
             out);
  for (size_t k = 0; k < ringing_.size(); ++k) out[k] += ringing_[k];
}

std::vector<std::int32_t> GprModel::BScan(const std::vector<AntennaPose>& poses, std::uint64_t seed,
                                          int threads) const {
  const int samples = gpr_.samples;
  std::vector<std::int32_t> data(poses.size() * samples);
  const double full = gpr_.bits == 8 ? 127.0 : gpr_.bits == 16 ? 32767.0 : 2147483647.0;
  const NormalTable& normal = NormalTable::Get();
  const float sigma = static_cast<float>(gpr_.noise_sigma);
  const std::uint64_t key = HashKey(seed, static_cast<std::uint64_t>(Stream::kGprNoise));
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    std::vector<float> trace(samples);
#pragma omp for schedule(static)
    for (size_t j = 0; j < poses.size(); ++j) {
      Trace(poses[j], trace);
      std::int32_t* out = &data[j * samples];
      for (int k = 0; k < samples; ++k) {
        const std::uint64_t bits = Mix64(key ^ (static_cast<std::uint64_t>(j) * samples + k));
        const double value = trace[k] + sigma * normal[bits];
        out[k] = static_cast<std::int32_t>(std::lround(std::clamp(value, -1.0, 1.0) * full));
      }
    }
  }
  return data;
}

}  // namespace trisense::sim
