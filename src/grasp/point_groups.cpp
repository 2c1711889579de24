// SPDX-License-Identifier: BSD-3-Clause
#include "point_groups.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace wsm::grasp::detail {

namespace {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// 21 bits per axis: cells of 1 cm cover ±10 km; beyond, keys wrap and cells merge, which costs
// distance checks but never changes the groups.
std::uint64_t cell_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  constexpr std::int64_t kBias = 1 << 20, kMask = (1 << 21) - 1;
  return (static_cast<std::uint64_t>((x + kBias) & kMask) << 42) |
         (static_cast<std::uint64_t>((y + kBias) & kMask) << 21) |
         static_cast<std::uint64_t>((z + kBias) & kMask);
}

}  // namespace

std::vector<std::vector<std::uint32_t>> euclidean_groups(const std::vector<Eigen::Vector3d>& points,
                                                         const std::vector<std::uint32_t>& subset,
                                                         double tolerance_m) {
  const std::size_t n = subset.size();
  std::vector<Eigen::Matrix<std::int64_t, 3, 1>> cell(n);
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>>
      cells;  // key -> positions in subset
  cells.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    // Clamped before the cast (far points only share cells: each pair's distance is checked).
    const Eigen::Vector3d c =
        (points[subset[k]] / tolerance_m).array().floor().cwiseMax(-1e12).cwiseMin(1e12);
    cell[k] = c.cast<std::int64_t>();
    cells[cell_key(cell[k].x(), cell[k].y(), cell[k].z())].push_back(static_cast<std::uint32_t>(k));
  }
  const double tol2 = tolerance_m * tolerance_m;
  UnionFind sets(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d& p = points[subset[k]];
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto it =
              cells.find(cell_key(cell[k].x() + dx, cell[k].y() + dy, cell[k].z() + dz));
          if (it == cells.end()) continue;
          for (const std::uint32_t j : it->second) {
            // Each pair once (j > k); pairs already in one set need no distance.
            if (j > k && (points[subset[j]] - p).squaredNorm() < tol2)
              sets.join(static_cast<std::uint32_t>(k), j);
          }
        }
      }
    }
  }
  std::unordered_map<std::uint32_t, std::size_t> group_of_root;
  std::vector<std::vector<std::uint32_t>> groups;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t root = sets.find(static_cast<std::uint32_t>(k));
    const auto [it, added] = group_of_root.try_emplace(root, groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(subset[k]);
  }
  for (auto& g : groups) std::sort(g.begin(), g.end());
  std::sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return groups;
}

}  // namespace wsm::grasp::detail
