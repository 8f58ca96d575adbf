#include "core/gpr_events/gpr_events.h"

#include <algorithm>
#include <cmath>

#include "core/gpr/processing.h"
#include "core/stats/order_statistics.h"

namespace trisense::core {

namespace {

// The first place, walking from scan `from` towards scan `to`, where `e`
// crosses `level` (interpolated between scans); `to` when it never does.
double Crossing(const std::vector<double>& e, double level, int from, int to) {
  const int step = to >= from ? 1 : -1;
  for (int j = from; j != to; j += step) {
    const int k = j + step;
    if (k < 0 || k >= static_cast<int>(e.size())) break;
    if ((e[j] >= level) != (e[k] >= level)) return j + step * (e[j] - level) / (e[j] - e[k]);
  }
  return static_cast<double>(to);
}

// Early-time energy of each scan against the background trace: per sample,
// the median over a running window of +-half scans, leaving out the scans
// marked in `skip` (unless too few would be left), evaluated every `stride`
// scans and held in between. `reference` gets the median energy of the
// background trace itself (direct wave and deck surface): the scale a
// plate's change of the early-time trace is measured on.
std::vector<double> EarlyEnergy(const Bscan& b, int k0, int k1, int half,
                                const std::vector<char>& skip, double* reference) {
  const int n = b.scans;
  const int stride = std::max(1, half / 20);
  std::vector<double> energy(n, 0.0);
  std::vector<double> background(k1 - k0 + 1);
  std::vector<int> rows;
  std::vector<double> column;
  std::vector<double> background_energy;
  for (int c = 0; c < n; c += stride) {
    const int lo = std::max(0, c - half), hi = std::min(n - 1, c + half);
    const int every = std::max(1, (hi - lo) / 200);
    rows.clear();
    for (int j = lo; j <= hi; j += every) {
      if (!skip[j]) rows.push_back(j);
    }
    if (static_cast<int>(rows.size()) < 10) {
      rows.clear();
      for (int j = lo; j <= hi; j += every) rows.push_back(j);
    }
    for (int k = k0; k <= k1; ++k) {
      column.clear();
      for (int j : rows) column.push_back(b.At(j, k));
      background[k - k0] = Median(column);
    }
    double e_background = 0.0;
    for (double v : background) e_background += v * v;
    background_energy.push_back(e_background);
    for (int j = c; j < std::min(n, c + stride); ++j) {
      double e = 0.0;
      for (int k = k0; k <= k1; ++k) e += std::pow(b.At(j, k) - background[k - k0], 2);
      energy[j] = e;
    }
  }
  *reference = Median(background_energy);
  return energy;
}

// Bars: runs above a quarter of a robust maximum, their ends where the
// energy crosses half the bar's own level; a bar must stand above the floor
// by min_bar_contrast of the background trace's energy (a metal plate
// changes the early-time trace by a good share of it; a permittivity that
// drifts along the deck or clutter, by far less).
std::vector<PlateBar> FindBars(const std::vector<double>& energy, double reference, double spm,
                               const GprEventOptions& o, double edge_offset_m) {
  std::vector<PlateBar> bars;
  const int n = static_cast<int>(energy.size());
  std::vector<double> sorted = energy;
  std::sort(sorted.begin(), sorted.end());
  const double high = sorted[static_cast<size_t>(o.bar_high_quantile * (sorted.size() - 1))];
  const double floor_level = Median(energy);
  const double threshold = floor_level + o.bar_threshold_share * (high - floor_level);
  const int max_gap = std::max(1, static_cast<int>(o.max_gap_m * spm));
  const int min_len = static_cast<int>(o.min_bar_m * spm);
  int j = 0;
  while (j < n) {
    if (energy[j] < threshold) {
      ++j;
      continue;
    }
    int end = j;
    int gap = 0;
    for (int k = j + 1; k < n; ++k) {
      if (energy[k] >= threshold) {
        end = k;
        gap = 0;
      } else if (++gap > max_gap) {
        break;
      }
    }
    if (end - j + 1 >= min_len) {
      // The bar's own level from its middle half, then half-level crossings.
      std::vector<double> middle(energy.begin() + j + (end - j) / 4,
                                 energy.begin() + end - (end - j) / 4 + 1);
      const double level = Median(middle);
      if (level - floor_level < o.min_bar_contrast * reference) {
        j = end + 1;
        continue;
      }
      const double half_level = floor_level + 0.5 * (level - floor_level);
      PlateBar bar;
      bar.level = level;
      const int mid = (j + end) / 2;
      bar.start_scan =
          Crossing(energy, half_level, mid, std::max(0, j - min_len)) + edge_offset_m * spm;
      bar.end_scan =
          Crossing(energy, half_level, mid, std::min(n - 1, end + min_len)) - edge_offset_m * spm;
      bar.start_m = bar.start_scan / spm;
      bar.end_m = bar.end_scan / spm;
      if (bar.length_m() >= o.min_bar_m) bars.push_back(bar);
    }
    j = end + 1;
  }
  return bars;
}

}  // namespace

double BarEdgeOffsetM(const AntennaFootprint& a) {
  constexpr double kSpeedOfLightMPerNs = 0.299792458;
  constexpr double kWidthPerRadius = 0.857;
  constexpr double kGrowthPerOffset = 0.40;
  constexpr double kHalfEnergyWidths = 0.545;  // Phi^-1(sqrt(1/2))
  const double radius_m = kSpeedOfLightMPerNs / a.center_freq_ghz / std::sqrt(a.eps_r) / 4.0 +
                          a.height_m / std::sqrt(a.eps_r + 1.0);
  return kGrowthPerOffset * a.tx_rx_offset_m - kHalfEnergyWidths * kWidthPerRadius * radius_m;
}

Expected<GprEvents> DetectPlateBars(const DztFile& dzt, const GprEventOptions& o,
                                    double edge_offset_m) {
  if (dzt.channels.empty() || dzt.scans() < 10)
    return Status::Error("GPR: too few scans to find plates");
  const double spm = dzt.headers[0].rhf_spm;
  if (spm <= 0.0)
    return Status::Error(
        "GPR: rhf_spm is 0: the file is not distance-triggered, plates cannot be placed");
  Bscan b = ToBscan(dzt, 0);
  GprEvents out;
  out.scans_per_m = spm;
  out.time_zero_sample = FindTimeZero(b);
  const int k0 = std::max(2, out.time_zero_sample - static_cast<int>(o.window_before_ns / b.dt_ns));
  const int k1 =
      std::min(b.samples - 1, out.time_zero_sample + static_cast<int>(o.window_after_ns / b.dt_ns));
  const int half = std::max(5, static_cast<int>(0.5 * o.background_window_m * spm));
  // First pass: the background from every scan; where plates cover much of
  // a short line, it leans towards them, but the bars still stand out. The
  // second pass leaves the scans of those bars out of the background, so it
  // is the bare deck's trace and the bars' level is even from end to end.
  std::vector<char> on_bar(b.scans, 0);
  double reference = 0.0;
  out.energy = EarlyEnergy(b, k0, k1, half, on_bar, &reference);
  out.bars = FindBars(out.energy, reference, spm, o, edge_offset_m);
  const int margin = static_cast<int>(o.min_bar_m * spm);
  for (const PlateBar& bar : out.bars) {
    const int lo = std::max(0, static_cast<int>(bar.start_scan) - margin);
    const int hi = std::min(b.scans - 1, static_cast<int>(bar.end_scan) + margin);
    for (int j = lo; j <= hi; ++j) on_bar[j] = 1;
  }
  if (!out.bars.empty()) {
    out.energy = EarlyEnergy(b, k0, k1, half, on_bar, &reference);
    out.bars = FindBars(out.energy, reference, spm, o, edge_offset_m);
  }
  return out;
}

}  // namespace trisense::core
