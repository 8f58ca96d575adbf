#pragma once
// The GPR side of the TSSMs (paper IV-B.1): a metal plate under the antenna
// gives a strong, flat bar early in the radargram, from the scan where the
// antenna reaches the plate's edge to the scan where it leaves the other
// edge. Bars are found on the early-time energy of each scan after removing
// the deck's background trace: a running median over scans, so rebar and
// noise do not bias it, taken again without the scans of the bars a first
// pass found, so the plates do not either, however much of a short line
// they cover. Their start and end are where the energy crosses half the
// bar's own level, interpolated between scans.
// Rebar echoes arrive later than the window, so they do not make bars.

#include <string>
#include <vector>

#include "core/io/dzt.h"
#include "core/io/option_keys.h"
#include "core/io/status.h"

namespace trisense::core {

struct GprEventOptions {
  double window_before_ns = 0.3;  // early-time window around the direct wave
  double window_after_ns = 0.7;
  double background_window_m = 4.0;  // running median length, metres of encoder distance
  double min_bar_m = 0.10;           // shorter bars are not plates
  double max_gap_m = 0.01;           // dips shorter than this inside a bar are bridged
  double min_bar_contrast = 0.01;  // a bar's rise over the floor, share of the background's energy
  // A bar is where the energy stands above the floor (its median) by this
  // share of the way to its high level (this quantile of the energy).
  double bar_threshold_share = 0.25;
  double bar_high_quantile = 0.995;

  template <class Self, class V>
  static void Keys(Self& o, V& v) {
    v({"window_before_ns", "ns", "early-time window before the direct wave", 0.0, 10},
      o.window_before_ns);
    v({"window_after_ns", "ns", "and after it", 0.05, 20}, o.window_after_ns);
    v({"background_window_m", "m", "running-median background length", 0.1, 100},
      o.background_window_m);
    v({"min_bar_m", "m", "shorter bars are not plates", 0.0, 5}, o.min_bar_m);
    v({"max_gap_m", "m", "dips shorter than this inside a bar are bridged", 0.0, 1}, o.max_gap_m);
    v({"min_bar_contrast", "",
       "a bar's rise over the floor, as a share of the background trace's early-time energy", 0.0,
       1.0},
      o.min_bar_contrast);
    v({"bar_threshold_share", "",
       "a bar stands above the floor by this share of the way to the high level", 0.01, 0.99},
      o.bar_threshold_share);
    v({"bar_high_quantile", "", "the energy's high level: this quantile of it", 0.5, 1.0},
      o.bar_high_quantile);
  }
  Status Check() const { return CheckOptions(*this); }
};

// What sets the GPR footprint on the deck: the antenna (rig.yaml `gpr:`),
// its centre frequency (the DZT header) and the concrete's permittivity.
struct AntennaFootprint {
  double center_freq_ghz = 0.0;
  double eps_r = 1.0;
  double height_m = 0.0;
  double tx_rx_offset_m = 0.0;
};

// How far outside a plate's true edge its bar's half-energy end lies. The
// antenna's footprint is taken as a Gaussian of width 0.857 A, A =
// lambda_c / 4 + h / sqrt(eps_r + 1) (Annan's footprint radius, lambda_c the
// wavelength in the concrete), over the plate's outline grown by 0.40 of the
// Tx-Rx offset (the plate echoes while either antenna is over it); the
// energy goes as the square of the plate's share of the footprint, so its
// half lies 0.545 widths inside the grown outline. Against the FDTD
// reference (../shared/data/gprmax): 0.4 mm where it measures 1.3 mm at
// 1.6 GHz, 20 mm up; -5.7 mm at 0.9 GHz, 50 mm up, where its 200 mm plate
// (too narrow to reach its full level) gives -3.6 mm.
double BarEdgeOffsetM(const AntennaFootprint& antenna);

struct PlateBar {
  double start_scan = 0.0;  // fractional scan index of the entering edge
  double end_scan = 0.0;    // of the leaving edge
  double start_m = 0.0;     // encoder distance, start_scan / spm
  double end_m = 0.0;
  double level = 0.0;  // median early-time energy on the bar
  double length_m() const { return end_m - start_m; }
};

struct GprEvents {
  std::vector<PlateBar> bars;
  std::vector<double> energy;  // per scan, for plots and tests
  int time_zero_sample = 0;
  double scans_per_m = 0.0;
};

// `edge_offset_m` (BarEdgeOffsetM) moves each bar's ends in.
Expected<GprEvents> DetectPlateBars(const DztFile& dzt, const GprEventOptions& options,
                                    double edge_offset_m);

}  // namespace trisense::core
