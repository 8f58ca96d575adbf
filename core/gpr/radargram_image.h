#pragma once
// A radargram as a picture: grey levels clipped at a percentile of the
// amplitudes, with axes of distance (m, from scans per metre) and two-way
// time (ns), and depth (m, from eps_r) on the right.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/gpr/processing.h"
#include "core/io/image.h"
#include "core/io/status.h"

namespace trisense::core {

struct RadargramStyle {
  double scans_per_m = 0.0;       // 0: the x axis counts scans
  double eps_r = 0.0;             // 0: no depth axis
  double clip_percentile = 99.0;  // amplitudes beyond this percentile saturate
  int max_width_px = 2400;        // longer radargrams are decimated across scans
  int height_px = 600;
  std::string title;
  std::vector<double> marker_scans;  // (fractional) scans marked by a red line, e.g. TSSMs
};

// The amplitudes as grey levels (128 at zero, 0 and 255 at the clip level of
// `clip_percentile`), resampled to width x height, row-major (rows are samples).
std::vector<std::uint8_t> RadargramGreyLevels(const Bscan& b, double clip_percentile, int width,
                                              int height);

ImageRgb8 RenderRadargram(const Bscan& b, const RadargramStyle& style);

}  // namespace trisense::core
