#include "core/gpr/processing.h"

#include <algorithm>
#include <cmath>

#include "core/io/check.h"

namespace trisense::core {

Bscan ToBscan(const DztFile& file, int channel) {
  TS_CHECK(channel >= 0 && channel < static_cast<int>(file.channels.size()));
  const Radargram& r = file.channels[channel];
  Bscan b;
  b.samples = r.samples;
  b.scans = r.scans;
  b.dt_ns = file.headers[channel].rhf_range / r.samples;
  b.t_first_ns = 0.0;
  b.data.assign(r.data.begin(), r.data.end());
  for (int s = 0; s < b.scans; ++s) {
    b.At(s, 0) = 0.0f;
    if (b.samples > 1) b.At(s, 1) = 0.0f;
  }
  return b;
}

int FindTimeZero(const Bscan& b) {
  std::vector<double> mean(b.samples, 0.0);
  for (int s = 0; s < b.scans; ++s) {
    for (int k = 0; k < b.samples; ++k) mean[k] += b.At(s, k);
  }
  for (double& m : mean) m /= std::max(1, b.scans);
  // Remove the DC level (unsigned data sits on an offset) before looking for the pulse.
  double dc = 0.0;
  for (double m : mean) dc += m;
  dc /= std::max(1, b.samples);
  double peak = 0.0;
  for (double& m : mean) {
    m -= dc;
    peak = std::max(peak, std::abs(m));
  }
  if (peak == 0.0) return 0;
  int k = 0;
  while (k < b.samples && std::abs(mean[k]) < 0.5 * peak) ++k;
  const double sign = mean[k] >= 0 ? 1.0 : -1.0;
  while (k + 1 < b.samples && sign * mean[k + 1] > sign * mean[k]) ++k;
  return k;
}

void ApplyTimeZero(Bscan& b, int zero_sample) {
  TS_CHECK(zero_sample >= 0 && zero_sample < b.samples);
  const int samples = b.samples - zero_sample;
  std::vector<float> out(static_cast<size_t>(samples) * b.scans);
  for (int s = 0; s < b.scans; ++s) {
    std::copy_n(&b.data[static_cast<size_t>(s) * b.samples + zero_sample], samples,
                &out[static_cast<size_t>(s) * samples]);
  }
  b.data = std::move(out);
  b.samples = samples;
  b.t_first_ns = 0.0;
}

void Dewow(Bscan& b, double window_ns) {
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * window_ns / b.dt_ns)));
  std::vector<double> prefix(b.samples + 1);
  for (int s = 0; s < b.scans; ++s) {
    prefix[0] = 0.0;
    for (int k = 0; k < b.samples; ++k) prefix[k + 1] = prefix[k] + b.At(s, k);
    for (int k = 0; k < b.samples; ++k) {
      const int lo = std::max(0, k - half);
      const int hi = std::min(b.samples, k + half + 1);
      b.At(s, k) -= static_cast<float>((prefix[hi] - prefix[lo]) / (hi - lo));
    }
  }
}

void RemoveBackground(Bscan& b, int window_scans) {
  if (b.scans == 0) return;
  if (window_scans <= 0 || window_scans >= b.scans) {
    std::vector<double> mean(b.samples, 0.0);
    for (int s = 0; s < b.scans; ++s) {
      for (int k = 0; k < b.samples; ++k) mean[k] += b.At(s, k);
    }
    for (int s = 0; s < b.scans; ++s) {
      for (int k = 0; k < b.samples; ++k) b.At(s, k) -= static_cast<float>(mean[k] / b.scans);
    }
    return;
  }
  // Running mean over scans, by prefix sums per sample.
  const Bscan in = b;
  std::vector<double> prefix(static_cast<size_t>(b.scans + 1) * b.samples, 0.0);
  for (int s = 0; s < b.scans; ++s) {
    for (int k = 0; k < b.samples; ++k) {
      prefix[static_cast<size_t>(s + 1) * b.samples + k] =
          prefix[static_cast<size_t>(s) * b.samples + k] + in.At(s, k);
    }
  }
  const int half = window_scans / 2;
  for (int s = 0; s < b.scans; ++s) {
    const int lo = std::max(0, s - half);
    const int hi = std::min(b.scans, s + half + 1);
    for (int k = 0; k < b.samples; ++k) {
      const double sum = prefix[static_cast<size_t>(hi) * b.samples + k] -
                         prefix[static_cast<size_t>(lo) * b.samples + k];
      b.At(s, k) = static_cast<float>(in.At(s, k) - sum / (hi - lo));
    }
  }
}

void GainTpow(Bscan& b, double power) {
  const double t_ref = b.samples * b.dt_ns;
  for (int k = 0; k < b.samples; ++k) {
    const double t = std::max(b.dt_ns, b.t_first_ns + k * b.dt_ns);
    const float g = static_cast<float>(std::pow(t / t_ref, power));
    for (int s = 0; s < b.scans; ++s) b.At(s, k) *= g;
  }
}

void GainAgc(Bscan& b, double window_ns) {
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * window_ns / b.dt_ns)));
  std::vector<double> prefix(b.samples + 1);
  for (int s = 0; s < b.scans; ++s) {
    prefix[0] = 0.0;
    for (int k = 0; k < b.samples; ++k)
      prefix[k + 1] = prefix[k] + static_cast<double>(b.At(s, k)) * b.At(s, k);
    std::vector<float> out(b.samples);
    for (int k = 0; k < b.samples; ++k) {
      const int lo = std::max(0, k - half);
      const int hi = std::min(b.samples, k + half + 1);
      const double rms = std::sqrt((prefix[hi] - prefix[lo]) / (hi - lo));
      out[k] = rms > 0.0 ? static_cast<float>(b.At(s, k) / rms) : 0.0f;
    }
    std::copy(out.begin(), out.end(), &b.data[static_cast<size_t>(s) * b.samples]);
  }
}

}  // namespace trisense::core
