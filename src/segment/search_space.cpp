// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/segment/search_space.h"

#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/segment/table_region.h"

namespace wsm::segment {

SearchSpace reduce_search_space(std::span<const Eigen::Vector3f> keypoints, std::span<const core::Plane> tables,
                                const SearchSpaceParams& p) {
  if (!(p.max_height_m >= 0) || !(p.below_table_m >= 0) || !(p.margin_m >= 0)) {
    throw std::invalid_argument(core::format_message("wsm::segment::reduce_search_space",
                                                     "max_height_m, below_table_m and margin_m must be >= 0, got ",
                                                     p.max_height_m, ", ", p.below_table_m, ", ", p.margin_m));
  }
  std::vector<TableRegion> regions;
  for (const core::Plane& t : tables) {
    if (t.has_bounds && t.bounds.hull.size() >= 3) regions.emplace_back(t, -p.below_table_m, p.max_height_m, p.margin_m);
  }
  SearchSpace out;
  out.total = keypoints.size();
  for (std::uint32_t i = 0; i < keypoints.size(); ++i) {
    const Eigen::Vector3f& k = keypoints[i];
    if (!k.allFinite()) continue;
    for (const TableRegion& r : regions) {
      if (r.contains(k.cast<double>())) {
        out.kept.push_back(i);
        break;
      }
    }
  }
  return out;
}

}  // namespace wsm::segment
