// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/octree/locality.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "wsm/core/format.h"

namespace wsm::octree {

LocalitySphere estimate_locality_sphere(const Eigen::Vector3d& centre, std::span<const Eigen::Vector3f> points,
                                        const LocalityParams& p) {
  const char* where = "wsm::octree::estimate_locality_sphere";
  if (!centre.allFinite()) throw std::invalid_argument(core::format_message(where, "the centre must be finite"));
  if (!(p.min_radius_m > 0) || !(p.max_radius_m >= p.min_radius_m) || !std::isfinite(p.max_radius_m) ||
      !(p.quantile >= 0 && p.quantile <= 1) || !(p.clearance_m >= 0) || !(p.target_radius_m >= 0))
    throw std::invalid_argument(core::format_message(where, "needs 0 < min_radius_m <= max_radius_m (finite), quantile "
                                                            "in [0, 1], clearance_m >= 0 and target_radius_m >= 0"));
  std::vector<float> d;
  for (const Eigen::Vector3f& q : points) {
    if (!q.allFinite()) continue;
    const double r = (q.cast<double>() - centre).norm();
    if (r > p.target_radius_m && r <= p.max_radius_m) d.push_back(static_cast<float>(r));
  }
  LocalitySphere s{centre, p.min_radius_m};
  if (d.empty()) return s;
  const auto k = static_cast<std::size_t>(std::floor(p.quantile * static_cast<double>(d.size() - 1)));
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end());
  s.radius_m = std::clamp(static_cast<double>(d[k]) + p.clearance_m, p.min_radius_m, p.max_radius_m);
  return s;
}

}  // namespace wsm::octree
