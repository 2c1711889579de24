// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Stable LSD radix sort of 64-bit keys (private to the octree module): returns the order
// (indices into `keys`) in ascending key order. Bytes that are the same in every key are
// skipped, so the points of one workspace (a few metres at a centimetre: 24 significant
// bits of 48) take three passes.

#include <array>
#include <cstdint>
#include <numeric>
#include <vector>

namespace wsm::octree::detail {

inline std::vector<std::uint32_t> radix_sort_order(const std::vector<std::uint64_t>& keys) {
  const std::size_t n = keys.size();
  std::vector<std::uint32_t> order(n), tmp(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n < 2) return order;
  std::uint64_t varying = 0;
  for (std::size_t i = 1; i < n; ++i) varying |= keys[i] ^ keys[0];
  for (int byte = 0; byte < 8; ++byte) {
    const int shift = 8 * byte;
    if (((varying >> shift) & 0xffu) == 0) continue;
    std::array<std::size_t, 257> start{};
    for (std::size_t i = 0; i < n; ++i) ++start[((keys[i] >> shift) & 0xffu) + 1];
    for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t idx = order[i];
      tmp[start[(keys[idx] >> shift) & 0xffu]++] = idx;
    }
    order.swap(tmp);
  }
  return order;
}

}  // namespace wsm::octree::detail
