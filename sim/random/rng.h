#pragma once
// Random streams for the simulator. There is no global generator: every
// component takes an Rng made from (seed, trial, stream), so adding a draw in
// one component never changes another's numbers, and results do not depend on
// the thread count.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace trisense::sim {

// One id per purpose; values are part of the reproducibility contract.
enum class Stream : std::uint64_t {
  kTexture = 1,
  kTrajectory = 2,
  kEncoder = 3,
  kGprNoise = 4,
  kRebar = 5,
  kCameraNoise = 6,
  kCalibration = 7,
  kFrameTiming = 8,
  kStudyVary = 9,  // eval/study: the per-trial draws of --vary
  kCameraGain = 10,
  kPermittivity = 11,  // deck.eps_r_sigma: eps_r along the deck
  kClutter = 12,       // gpr.clutter: the slab's point scatterers
};

// SplitMix64 finaliser: a good 64-bit mixing function.
constexpr std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A 64-bit key from several; order matters.
constexpr std::uint64_t HashKey(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0,
                                std::uint64_t d = 0) {
  return Mix64(Mix64(Mix64(Mix64(a) ^ b) ^ c) ^ d);
}

// xoshiro256** seeded through SplitMix64.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t trial, Stream stream) {
    std::uint64_t s = HashKey(seed, trial, static_cast<std::uint64_t>(stream));
    for (auto& word : state_) {
      s += 0x9e3779b97f4a7c15ULL;
      word = Mix64(s);
    }
  }

  std::uint64_t Next() {
    const std::uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1).
  double Uniform() { return (Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal by Box-Muller (portable, unlike std::normal_distribution).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }
  // Exponential with the given rate (events per unit).
  double Exponential(double rate) {
    double u = Uniform();
    while (u <= 0.0) u = Uniform();
    return -std::log(u) / rate;
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t state_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace trisense::sim
