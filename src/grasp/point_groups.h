// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Single-linkage (Euclidean) grouping of a subset of points, private to grasp: the decomposition
// splits the points no primitive explains into the parts still to fit (a mug's handle). grasp
// sits just above core and cannot use segment's cloud clustering.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace wsm::grasp::detail {

/// The connected groups of `points[subset]` when points closer than `tolerance_m` are linked;
/// largest first (ties: the smaller first index first), indices into `points` ascending.
/// Points are binned in cubic cells of side `tolerance_m`, so a point's neighbours are in its
/// own and the 26 adjacent cells. `tolerance_m` > 0; every index of `subset` < points.size().
[[nodiscard]] std::vector<std::vector<std::uint32_t>> euclidean_groups(
    const std::vector<Eigen::Vector3d>& points, const std::vector<std::uint32_t>& subset,
    double tolerance_m);

}  // namespace wsm::grasp::detail
