// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// SplitMix64 (Steele, Lea, Flood 2014): a tiny fixed generator for seeded choices
// (kd-forest splits, surface samples), the same numbers on every platform and library.

#include <cstdint>

namespace wsm::core {

struct SplitMix {
  std::uint64_t state = 0;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  ///< [0, 1)
};

}  // namespace wsm::core
