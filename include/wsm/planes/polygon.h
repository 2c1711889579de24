// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Nearness of convex polygons in a plane's 2D frame (planes::PlaneFrame): whether a new piece of
// a plane attaches to a tracked plane's hull (update_planes), and whether two clusters' footprints
// on a table come close enough to be one upright volume (scene::cluster_objects).

#include <Eigen/Core>
#include <vector>

#include "wsm/planes/export.h"

namespace wsm::planes {

/// True when two convex polygons, counter-clockwise (or point sets of 1-2 vertices), overlap or
/// come within `gap` of each other (the least distance between their edges). Empty: false.
/// O(|a|·|b|).
[[nodiscard]] WSM_PLANES_EXPORT bool polygons_within(const std::vector<Eigen::Vector2d>& a,
                                                     const std::vector<Eigen::Vector2d>& b,
                                                     double gap);

}  // namespace wsm::planes
