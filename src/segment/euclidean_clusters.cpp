// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/segment/euclidean_clusters.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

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

// Cell key → cell id, open addressing with linear probing (several times faster than
// std::unordered_map on the neighbour lookups, which dominate).
class CellTable {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  explicit CellTable(std::size_t max_cells) {
    std::size_t size = 16;
    while (size < 2 * max_cells) size *= 2;
    keys_.assign(size, -1);
    ids_.assign(size, kNone);
    mask_ = size - 1;
  }
  // The id of `key`, inserting it with `id` when absent; second: whether it was inserted.
  std::pair<std::uint32_t, bool> insert(std::int64_t key, std::uint32_t id) {
    for (std::size_t s = slot(key);; s = (s + 1) & mask_) {
      if (keys_[s] == key) return {ids_[s], false};
      if (keys_[s] < 0) {
        keys_[s] = key, ids_[s] = id;
        return {id, true};
      }
    }
  }
  [[nodiscard]] std::uint32_t find(std::int64_t key) const {
    for (std::size_t s = slot(key);; s = (s + 1) & mask_) {
      if (keys_[s] == key) return ids_[s];
      if (keys_[s] < 0) return kNone;
    }
  }

 private:
  [[nodiscard]] std::size_t slot(std::int64_t key) const {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
  }
  std::vector<std::int64_t> keys_;  ///< -1: empty (real keys are non-negative)
  std::vector<std::uint32_t> ids_;
  std::size_t mask_ = 0;
};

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
  // Bin the points: cell ids in order of first appearance (an open-addressing table of the
  // cells' keys), then the points grouped by cell with a counting sort.
  CellTable table(pts.size());
  std::vector<std::uint32_t> cell_of_point(pts.size());
  std::vector<Eigen::Vector3i> coord;  // per cell
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector3i c = ((cloud.positions[pts[k]].cast<double>() - lo) / cell).array().floor().cast<int>();
    const auto [id, fresh] = table.insert(key_of(c.x(), c.y(), c.z()), static_cast<std::uint32_t>(coord.size()));
    if (fresh) coord.push_back(c);
    cell_of_point[k] = id;
  }
  const std::size_t cells = coord.size();
  std::vector<std::size_t> cell_begin(cells + 1, 0);  // cell c holds order[cell_begin[c] .. cell_begin[c+1])
  for (std::uint32_t c : cell_of_point) ++cell_begin[c + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_begin[c + 1] += cell_begin[c];
  std::vector<std::uint32_t> order(pts.size());
  {
    std::vector<std::size_t> fill(cell_begin.begin(), cell_begin.end() - 1);
    for (std::uint32_t k = 0; k < pts.size(); ++k) order[fill[cell_of_point[k]]++] = k;
  }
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
  // Points of each cell contiguous (cell order), and each cell's bounding box.
  std::vector<Eigen::Vector3f> sorted_pts(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) sorted_pts[r] = cloud.positions[pts[order[r]]];
  std::vector<Eigen::AlignedBox3f> box(cells);
  for (std::uint32_t c = 0; c < cells; ++c) {
    for (std::size_t r = cell_begin[c]; r < cell_begin[c + 1]; ++r) box[c].extend(sorted_pts[r]);
  }
  const auto tol = static_cast<float>(p.tolerance_m);
  const float tol2 = tol * tol;
  // True when some pair of points of cells c and n is closer than the tolerance. Points of c
  // farther than it from n's box cannot pair and are skipped.
  auto linked = [&](std::uint32_t c, std::uint32_t n) {
    if (box[c].squaredExteriorDistance(box[n]) >= tol2) return false;
    for (std::size_t a = cell_begin[c]; a < cell_begin[c + 1]; ++a) {
      const Eigen::Vector3f& pa = sorted_pts[a];
      if (box[n].squaredExteriorDistance(pa) >= tol2) continue;
      for (std::size_t b = cell_begin[n]; b < cell_begin[n + 1]; ++b) {
        if ((sorted_pts[b] - pa).squaredNorm() < tol2) return true;
      }
    }
    return false;
  };
  // Two passes: the adjacent cells first (on a densely sampled surface they join at their first
  // pair), then the cells two apart, which by then are mostly in one set and skipped unseen.
  DisjointSets sets(cells);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::uint32_t c = 0; c < cells; ++c) {
      const Eigen::Vector3i& cc = coord[c];
      for (const Eigen::Vector3i& d : offsets) {
        if ((d.cwiseAbs().maxCoeff() == 1) != (pass == 0)) continue;
        const Eigen::Vector3i nc = cc + d;
        if ((nc.array() < 0).any()) continue;
        const std::uint32_t n = table.find(key_of(nc.x(), nc.y(), nc.z()));
        if (n == CellTable::kNone) continue;
        if (sets.find(c) != sets.find(n) && linked(c, n)) sets.join(c, n);
      }
    }
  }
  // Gather points by the root of their cell, in ascending point index (clusters numbered in
  // order of their smallest index: deterministic).
  std::vector<std::uint32_t> by_index(pts.size());
  std::iota(by_index.begin(), by_index.end(), 0u);
  if (!std::is_sorted(pts.begin(), pts.end())) {
    std::sort(by_index.begin(), by_index.end(), [&](std::uint32_t a, std::uint32_t b) { return pts[a] < pts[b]; });
  }
  std::vector<std::int32_t> cluster_of_root(cells, -1);
  for (std::uint32_t k : by_index) {
    const std::uint32_t root = sets.find(cell_of_point[k]);
    if (cluster_of_root[root] < 0) {
      cluster_of_root[root] = static_cast<std::int32_t>(clusters.size());
      clusters.emplace_back();
    }
    clusters[static_cast<std::size_t>(cluster_of_root[root])].push_back(pts[k]);
  }
  std::erase_if(clusters, [&](const auto& c) { return c.size() < p.min_points || c.size() > p.max_points; });
  std::stable_sort(clusters.begin(), clusters.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace wsm::segment
