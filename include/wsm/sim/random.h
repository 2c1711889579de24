// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace wsm::sim {

/// The simulator's random source: a 64-bit Mersenne Twister with draws computed here rather
/// than by std::*_distribution (whose algorithms differ between standard libraries), so a seed
/// gives the same scene on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n); n > 0.
  std::uint64_t index(std::uint64_t n) { return static_cast<std::uint64_t>(uniform() * static_cast<double>(n)) % n; }
  /// Standard normal by Box-Muller (one of the pair is discarded, keeping draws independent of
  /// call order).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }
  /// A new independent stream derived from this one (for per-object or per-view randomness).
  Random split() { return Random(engine_()); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace wsm::sim
