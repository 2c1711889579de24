// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/plane.h"

#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

Plane Plane::from_point_normal(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const double len = normal.norm();
  if (!point.allFinite() || !normal.allFinite() || len < 1e-12) {
    throw std::invalid_argument(format_message("wsm::core::Plane::from_point_normal",
                                               "normal=(", normal.transpose(), ") point=(",
                                               point.transpose(), ") must be finite, normal != 0"));
  }
  Plane plane;
  plane.normal = normal / len;
  plane.offset = -plane.normal.dot(point);
  return plane;
}

Plane Plane::oriented_towards(const Eigen::Vector3d& viewpoint) const {
  Plane p = *this;
  if (signed_distance(viewpoint) < 0) {
    p.normal = -p.normal;
    p.offset = -p.offset;
  }
  return p;
}

}  // namespace wsm::core
