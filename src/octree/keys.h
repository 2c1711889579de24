// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// OctoMap's key grid (private to the octree module): 16-bit keys per axis, key 32768 at the
// coordinate 0, finest cell [ (k - 32768)·res, (k - 32767)·res ).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

namespace wsm::octree::detail {

inline constexpr int kDepth = 16;
inline constexpr std::int64_t kKeyOffset = 32768;
inline constexpr std::int64_t kKeyCount = 65536;

using Key = std::array<std::uint32_t, 3>;

/// The finest key of coordinate `x`, or nullopt outside the root cube / not finite.
inline std::optional<std::uint32_t> key_of(double x, double inv_resolution) {
  const double k = std::floor(x * inv_resolution) + static_cast<double>(kKeyOffset);
  if (!(k >= 0.0 && k < static_cast<double>(kKeyCount))) return std::nullopt;
  return static_cast<std::uint32_t>(k);
}

inline std::optional<Key> key_of(const Eigen::Vector3d& p, double inv_resolution) {
  const auto x = key_of(p.x(), inv_resolution), y = key_of(p.y(), inv_resolution),
             z = key_of(p.z(), inv_resolution);
  if (!x || !y || !z) return std::nullopt;
  return Key{*x, *y, *z};
}

/// Child index of `key` below a node at `depth` (OctoMap's order: bit 0 x, bit 1 y, bit 2 z).
inline unsigned child_index(const Key& key, int depth) {
  const int bit = kDepth - 1 - depth;
  return ((key[0] >> bit) & 1u) | (((key[1] >> bit) & 1u) << 1) | (((key[2] >> bit) & 1u) << 2);
}

/// Key origin of child `i` of the node at `origin`, `depth`.
inline Key child_origin(const Key& origin, int depth, unsigned i) {
  const std::uint32_t half = 1u << (kDepth - 1 - depth);
  return {origin[0] + ((i & 1u) ? half : 0u), origin[1] + ((i & 2u) ? half : 0u),
          origin[2] + ((i & 4u) ? half : 0u)};
}

/// Number of finest cells along the edge of a node at `depth`.
inline std::uint32_t span(int depth) { return 1u << (kDepth - depth); }

/// Lowest corner of a node, metres.
inline Eigen::Vector3d corner(const Key& origin, double resolution) {
  return {(static_cast<double>(origin[0]) - kKeyOffset) * resolution,
          (static_cast<double>(origin[1]) - kKeyOffset) * resolution,
          (static_cast<double>(origin[2]) - kKeyOffset) * resolution};
}

/// 48-bit Morton code whose three top bits are the child index at depth 0, and so on down.
inline std::uint64_t morton(const Key& key) {
  auto spread = [](std::uint64_t v) {
    v &= 0xffffull;
    v = (v | (v << 16)) & 0x0000ff0000ffull;
    v = (v | (v << 8)) & 0x00f00f00f00full;
    v = (v | (v << 4)) & 0x0c30c30c30c3ull;
    v = (v | (v << 2)) & 0x249249249249ull;
    return v;
  };
  return spread(key[0]) | (spread(key[1]) << 1) | (spread(key[2]) << 2);
}

/// The key of a Morton code (the inverse of `morton`).
inline Key unmorton(std::uint64_t code) {
  auto compact = [](std::uint64_t v) {
    v &= 0x249249249249ull;
    v = (v | (v >> 2)) & 0x0c30c30c30c3ull;
    v = (v | (v >> 4)) & 0x00f00f00f00full;
    v = (v | (v >> 8)) & 0x0000ff0000ffull;
    v = (v | (v >> 16)) & 0xffffull;
    return static_cast<std::uint32_t>(v);
  };
  return {compact(code), compact(code >> 1), compact(code >> 2)};
}

}  // namespace wsm::octree::detail
