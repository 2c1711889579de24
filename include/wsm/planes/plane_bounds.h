// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/plane.h"
#include "wsm/planes/export.h"

namespace wsm::planes {

/// The bounds of a plane's points (seed 001 §III): the points projected on `plane`, their 2D
/// oriented bounding box with axes from their covariance, and their exact convex hull (Andrew's
/// monotone chain over the few points near the border: a point with points strictly on all four
/// diagonal sides of it, found on a grid, cannot be a hull vertex and is not sorted). Non-finite points are skipped. Fewer than three
/// distinct points give a degenerate box and a hull of those points with zero area.
[[nodiscard]] WSM_PLANES_EXPORT core::PlaneBounds plane_bounds(const core::Plane& plane,
                                                               std::span<const Eigen::Vector3d> points);

/// The same with the box's major axis given (projected on the plane; zero: from the points),
/// for points that are not all of the plane's, e.g. an old hull plus new points (update_planes).
[[nodiscard]] WSM_PLANES_EXPORT core::PlaneBounds plane_bounds(const core::Plane& plane,
                                                               std::span<const Eigen::Vector3d> points,
                                                               const Eigen::Vector3d& major_axis);

/// The same for `cloud.positions[inliers]`.
[[nodiscard]] WSM_PLANES_EXPORT core::PlaneBounds plane_bounds(const core::Plane& plane, const core::Cloud& cloud,
                                                               std::span<const std::uint32_t> inliers);

/// Splits a plane's inliers into connected components on the plane (the seed's future work:
/// two tables at the same height are two bounded planes). The points are binned into square
/// cells of `cell_m` on the plane and 8-connected occupied cells form a component, so gaps
/// wider than 2·√2·cell_m always separate and gaps narrower than cell_m never do. When the
/// inliers span more than 2^22 cells the cells grow until they do not (reported in
/// `cell_used_m`; cells below 1 nm are taken as 1 nm). Components are ordered by size, largest
/// first, indices ascending within. Throws std::invalid_argument for cell_m ≤ 0, and
/// std::out_of_range for an index out of range.
struct PlaneComponents {
  std::vector<std::vector<std::uint32_t>> components;
  double cell_used_m = 0;
};
[[nodiscard]] WSM_PLANES_EXPORT PlaneComponents split_plane_components(const core::Plane& plane,
                                                                       const core::Cloud& cloud,
                                                                       std::span<const std::uint32_t> inliers,
                                                                       double cell_m);

}  // namespace wsm::planes
