// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/segment/export.h"

namespace wsm::segment {

struct EuclideanClusterParams {
  /// Points closer than this are in one cluster. 2.5 cm: at PCL's customary 2 cm the handle of
  /// the detergent bottle in the PCL milk scene (Kinect, 0.7 m) splits off its body.
  double tolerance_m = 0.025;
  std::size_t min_points = 100;     ///< smaller clusters are dropped
  std::size_t max_points = 1u << 24;  ///< larger clusters are dropped
};

/// Euclidean clustering (single linkage at `tolerance_m`, the same partition as PCL's
/// EuclideanClusterExtraction) of `cloud.positions[indices]`; non-finite points are skipped.
/// Exact and without a kd-tree: the points are binned in cubic cells of side tolerance/√3, so
/// all points of a cell are within the tolerance of each other and form one set; two cells are
/// joined when any pair of their points is closer than the tolerance, which is checked only for
/// cells not yet in one set and stops at the first such pair. Clusters are ordered by size,
/// largest first, with ascending indices; deterministic. Throws std::invalid_argument for a
/// non-positive tolerance, min_points > max_points, an index out of range, or points spread
/// over more than 2^20 cells along an axis.
[[nodiscard]] WSM_SEGMENT_EXPORT std::vector<std::vector<std::uint32_t>> euclidean_clusters(
    const core::Cloud& cloud, std::span<const std::uint32_t> indices, const EuclideanClusterParams& params = {});

}  // namespace wsm::segment
