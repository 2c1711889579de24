// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plane_grid.h"
#include "wsm/core/format.h"
#include "wsm/planes/plane_bounds.h"

namespace wsm::planes {

PlaneComponents split_plane_components(const core::Plane& plane, const core::Cloud& cloud,
                                       std::span<const std::uint32_t> inliers, double cell_m) {
  if (!(cell_m > 0) || !std::isfinite(cell_m)) {
    throw std::invalid_argument(
        core::format_message("wsm::planes::split_plane_components", "cell_m must be a positive length, got ", cell_m));
  }
  Eigen::Vector3d anchor = plane.project(Eigen::Vector3d::Zero());
  for (std::uint32_t i : inliers) {
    if (i < cloud.size() && cloud.positions[i].allFinite()) {
      anchor = cloud.positions[i].cast<double>();
      break;
    }
  }
  detail::PlaneGrid grid(PlaneFrame(plane, anchor), cloud, inliers, cell_m);
  PlaneComponents out;
  out.cell_used_m = grid.size() > 0 ? grid.cell_m() : cell_m;
  for (const auto& slots : grid.components()) {
    std::vector<std::uint32_t>& c = out.components.emplace_back();
    c.reserve(slots.size());
    for (std::uint32_t s : slots) c.push_back(grid.index(s));
    if (!std::is_sorted(c.begin(), c.end())) std::sort(c.begin(), c.end());
  }
  return out;
}

}  // namespace wsm::planes
