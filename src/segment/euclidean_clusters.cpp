// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/segment/euclidean_clusters.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "wsm/core/format.h"

namespace wsm::segment {

namespace {

struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];  // path halving
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // smaller root wins: deterministic
  }
};

constexpr int kBits = 21;  // cell coordinates per axis, packed in one 64-bit key
constexpr std::int64_t kMaxCells = std::int64_t{1} << 20;

std::int64_t key_of(std::int64_t x, std::int64_t y, std::int64_t z) { return (x << (2 * kBits)) | (y << kBits) | z; }

}  // namespace

std::vector<std::vector<std::uint32_t>> euclidean_clusters(const core::Cloud& cloud,
                                                           std::span<const std::uint32_t> indices,
                                                           const EuclideanClusterParams& p) {
  constexpr const char* where = "wsm::segment::euclidean_clusters";
  if (!(p.tolerance_m > 0) || !std::isfinite(p.tolerance_m) || p.min_points > p.max_points) {
    throw std::invalid_argument(core::format_message(where, "needs tolerance_m > 0 (got ", p.tolerance_m,
                                                     ") and min_points <= max_points"));
  }
  std::vector<std::uint32_t> pts;
  pts.reserve(indices.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (std::uint32_t i : indices) {
    if (i >= cloud.size()) {
      throw std::invalid_argument(core::format_message(where, "index ", i, " of a cloud of ", cloud.size(), " points"));
    }
    const Eigen::Vector3f& x = cloud.positions[i];
    if (!x.allFinite()) continue;
    pts.push_back(i);
    lo = lo.cwiseMin(x.cast<double>()), hi = hi.cwiseMax(x.cast<double>());
  }
  std::vector<std::vector<std::uint32_t>> clusters;
  if (pts.empty()) return clusters;
  const double cell = p.tolerance_m / std::sqrt(3.0);
  if (((hi - lo) / cell).maxCoeff() >= static_cast<double>(kMaxCells)) {
    throw std::invalid_argument(core::format_message(where, "the points span more than 2^20 cells of ", cell,
                                                     " m along an axis; cluster smaller regions"));
  }
  // Bin the points: sort by cell key, then one entry per occupied cell.
  std::vector<std::int64_t> key(pts.size());
  std::vector<Eigen::Vector3i> coord(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector3d c = ((cloud.positions[pts[k]].cast<double>() - lo) / cell).array().floor();
    coord[k] = c.cast<int>();
    key[k] = key_of(coord[k].x(), coord[k].y(), coord[k].z());
  }
  std::vector<std::uint32_t> order(pts.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] < key[b] || (key[a] == key[b] && pts[a] < pts[b]);
  });
  std::vector<std::size_t> cell_begin;  // cell c holds order[cell_begin[c] .. cell_begin[c+1])
  std::unordered_map<std::int64_t, std::uint32_t> cell_of_key;
  for (std::size_t r = 0; r < order.size(); ++r) {
    if (r == 0 || key[order[r]] != key[order[r - 1]]) {
      cell_of_key.emplace(key[order[r]], static_cast<std::uint32_t>(cell_begin.size()));
      cell_begin.push_back(r);
    }
  }
  const std::size_t cells = cell_begin.size();
  cell_begin.push_back(order.size());
  // Neighbour offsets whose cells can hold points closer than the tolerance: the gap between
  // the cells, cell·sqrt(Σ max(|d|−1, 0)²), is below it (|d| ≤ 2 since the tolerance is √3 cells).
  std::vector<Eigen::Vector3i> offsets;
  for (int dx = -2; dx <= 2; ++dx) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dz = -2; dz <= 2; ++dz) {
        const Eigen::Vector3i d(dx, dy, dz);
        if (std::make_tuple(dx, dy, dz) <= std::make_tuple(0, 0, 0)) continue;  // each pair once
        const Eigen::Vector3d gap = (d.cwiseAbs().array() - 1).max(0).cast<double>();
        if (gap.squaredNorm() < 3.0) offsets.push_back(d);
      }
    }
  }
  const auto tol2 = static_cast<float>(p.tolerance_m * p.tolerance_m);
  DisjointSets sets(cells);
  for (std::uint32_t c = 0; c < cells; ++c) {
    const Eigen::Vector3i& cc = coord[order[cell_begin[c]]];
    for (const Eigen::Vector3i& d : offsets) {
      const Eigen::Vector3i nc = cc + d;
      if ((nc.array() < 0).any()) continue;
      const auto it = cell_of_key.find(key_of(nc.x(), nc.y(), nc.z()));
      if (it == cell_of_key.end()) continue;
      const std::uint32_t n = it->second;
      if (sets.find(c) == sets.find(n)) continue;
      bool linked = false;
      for (std::size_t a = cell_begin[c]; a < cell_begin[c + 1] && !linked; ++a) {
        const Eigen::Vector3f& pa = cloud.positions[pts[order[a]]];
        for (std::size_t b = cell_begin[n]; b < cell_begin[n + 1]; ++b) {
          if ((cloud.positions[pts[order[b]]] - pa).squaredNorm() < tol2) {
            linked = true;
            break;
          }
        }
      }
      if (linked) sets.join(c, n);
    }
  }
  // Gather points by the root of their cell, in ascending point index.
  std::unordered_map<std::uint32_t, std::size_t> cluster_of_root;
  std::vector<std::uint32_t> cell_of_point(pts.size());
  for (std::uint32_t c = 0; c < cells; ++c) {
    for (std::size_t r = cell_begin[c]; r < cell_begin[c + 1]; ++r) cell_of_point[order[r]] = c;
  }
  std::vector<std::size_t> by_index(pts.size());
  std::iota(by_index.begin(), by_index.end(), std::size_t{0});
  std::sort(by_index.begin(), by_index.end(), [&](std::size_t a, std::size_t b) { return pts[a] < pts[b]; });
  for (std::size_t k : by_index) {
    const std::uint32_t root = sets.find(cell_of_point[k]);
    auto [it, fresh] = cluster_of_root.emplace(root, clusters.size());
    if (fresh) clusters.emplace_back();
    clusters[it->second].push_back(pts[k]);
  }
  std::erase_if(clusters, [&](const auto& c) { return c.size() < p.min_points || c.size() > p.max_points; });
  std::stable_sort(clusters.begin(), clusters.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace wsm::segment
