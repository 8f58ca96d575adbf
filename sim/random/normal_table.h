#pragma once
// Standard-normal deviates from random bits by table look-up: 4096 equally
// likely quantiles (tails cut at 3.5 sigma). For sensor noise on millions of
// samples, where log and cos per sample would dominate the cost.

#include <array>
#include <cmath>
#include <cstdint>

namespace trisense::sim {

class NormalTable {
 public:
  static constexpr int kBits = 12;
  static constexpr int kSize = 1 << kBits;

  // The quantiles (i + 1/2) / kSize of the standard normal, by bisection on erfc.
  NormalTable() {
    for (int i = 0; i < kSize; ++i) {
      const double p = (i + 0.5) / kSize;
      double lo = -8.0, hi = 8.0;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      table_[i] = static_cast<float>(0.5 * (lo + hi));
    }
  }
  // A deviate from the low kBits of `bits`.
  float operator[](std::uint64_t bits) const { return table_[bits & (kSize - 1)]; }
  // The kSize deviates, for loops that index them directly.
  const float* data() const { return table_.data(); }

  static const NormalTable& Get() {
    static const NormalTable table;
    return table;
  }

 private:
  std::array<float, kSize> table_;
};

}  // namespace trisense::sim
