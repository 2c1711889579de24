// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/plane.h"

#include <algorithm>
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
    // The bounds follow the normal: the hull stays counter-clockwise seen from its side (the
    // half-plane tests of segment::TableRegion rely on it), and the box's z stays along it —
    // half a turn about the box's x keeps the frame right-handed and the extents as they are.
    std::reverse(p.bounds.hull.begin(), p.bounds.hull.end());
    p.bounds.T_frame_box.linear().col(1) *= -1;
    p.bounds.T_frame_box.linear().col(2) *= -1;
  }
  return p;
}

}  // namespace wsm::core
