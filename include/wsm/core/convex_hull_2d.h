// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Convex hull of points in a plane, shared by the planes' bounds (seed 001 §III) and the
// footprints of grasp's bounding volumes (seed 002 §IV-B).

#include <Eigen/Core>
#include <vector>

#include "wsm/core/export.h"

namespace wsm::core {

/// Andrew's monotone chain over points already sorted by (x, y), which callers that bucket
/// their points can produce faster than a sort: the hull counter-clockwise, without collinear
/// vertices. Duplicates are removed from `sorted` in place. Fewer than 3 vertices when the
/// points are collinear or coincide. The points must be finite.
[[nodiscard]] WSM_CORE_EXPORT std::vector<Eigen::Vector2d> convex_hull_of_sorted(
    std::vector<Eigen::Vector2d>& sorted);

/// The same hull of points in any order; non-finite points are left out.
[[nodiscard]] WSM_CORE_EXPORT std::vector<Eigen::Vector2d> convex_hull_2d(
    std::vector<Eigen::Vector2d> points);

}  // namespace wsm::core
