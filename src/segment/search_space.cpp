// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/segment/search_space.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/planes/normals.h"
#include "wsm/segment/table_region.h"

namespace wsm::segment {

SearchSpace reduce_search_space(std::span<const Eigen::Vector3f> keypoints, std::span<const core::Plane> tables,
                                const SearchSpaceParams& p) {
  if (!(p.max_height_m >= 0) || !(p.below_table_m >= 0) || !(p.margin_m >= 0) || !(p.min_height_m >= 0) ||
      !(p.min_height_m < p.max_height_m || p.max_height_m == 0)) {
    throw std::invalid_argument(core::format_message("wsm::segment::reduce_search_space",
                                                     "need max_height_m, below_table_m, margin_m, min_height_m >= 0 and "
                                                     "min_height_m < max_height_m; got max_height_m=", p.max_height_m,
                                                     " below_table_m=", p.below_table_m, " margin_m=", p.margin_m,
                                                     " min_height_m=", p.min_height_m));
  }
  std::vector<TableRegion> regions;
  for (const core::Plane& t : tables) {
    const double lowest = p.min_height_m > 0 ? p.min_height_m : -p.below_table_m;
    if (t.has_bounds && t.bounds.hull.size() >= 3) regions.emplace_back(t, lowest, p.max_height_m, p.margin_m);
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

TableSearch table_search_space(const core::Cloud& cloud, std::span<const Eigen::Vector3f> keypoints,
                               const TableSearchParams& p) {
  using Clock = std::chrono::steady_clock;
  TableSearch out;
  auto t0 = Clock::now();
  std::vector<Eigen::Vector3f> normals;
  if (!cloud.is_organized() && p.planes.use_normals) normals = planes::knn_normals(cloud, {.threads = p.planes.threads});
  const planes::PlaneExtraction ex = planes::extract_planes(cloud, normals, p.planes);
  out.table = select_table(ex.planes, cloud.T_cloud_sensor.translation(), p.table);
  out.planes_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  t0 = Clock::now();
  if (out.table.index >= 0) {
    out.table_plane = ex.planes[static_cast<std::size_t>(out.table.index)].plane;
    out.space = reduce_search_space(keypoints, std::span<const core::Plane>(&*out.table_plane, 1), p.search);
  } else {
    out.space.total = keypoints.size();
    for (std::uint32_t i = 0; i < keypoints.size(); ++i) {
      if (keypoints[i].allFinite()) out.space.kept.push_back(i);
    }
  }
  out.search_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

}  // namespace wsm::segment
