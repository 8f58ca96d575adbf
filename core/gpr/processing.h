#pragma once
// The radargram processing chain users know from readgssi and GPRPy, on one
// channel held as floats (scan-major): time-zero, dewow, background removal,
// and gain (tpow, AGC). Each step is a plain function of the data.

#include <vector>

#include "core/io/dzt.h"

namespace trisense::core {

struct Bscan {
  int samples = 0;
  int scans = 0;
  double dt_ns = 0.0;       // sample interval
  double t_first_ns = 0.0;  // time of sample 0 relative to time zero
  std::vector<float> data;  // data[scan * samples + k]

  float& At(int scan, int k) { return data[static_cast<size_t>(scan) * samples + k]; }
  float At(int scan, int k) const { return data[static_cast<size_t>(scan) * samples + k]; }
};

// Channel `channel` of a DZT as floats; the two trace words (samples 0 and 1) are set to 0.
Bscan ToBscan(const DztFile& file, int channel = 0);

// The sample of the direct wave: where the mean trace first reaches half its
// largest absolute value, refined to the peak of that lobe.
int FindTimeZero(const Bscan& b);
// Drops the samples before `zero_sample`, so that time zero is sample 0.
void ApplyTimeZero(Bscan& b, int zero_sample);
// Removes the low-frequency "wow": subtracts a running mean `window_ns` long from every trace.
void Dewow(Bscan& b, double window_ns);
// Subtracts the mean trace (over all scans, or a running window of `window_scans` when > 0).
void RemoveBackground(Bscan& b, int window_scans = 0);
// Power gain: multiplies sample k by (t_k / t_ref)^power, t from time zero.
void GainTpow(Bscan& b, double power);
// Automatic gain control: divides by the RMS over a window `window_ns` long.
void GainAgc(Bscan& b, double window_ns);

}  // namespace trisense::core
