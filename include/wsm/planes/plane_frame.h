// SPDX-License-Identifier: BSD-3-Clause
// A 2D coordinate frame on a plane: bounds, components, and the segment module's table regions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wsm/core/plane.h"

namespace wsm::planes {

/// Orthonormal (u, v, n) with u × v = n, origin on the plane near `anchor`. 2D coordinates are
/// offsets from the origin, so points far from the cloud's origin keep their precision.
struct PlaneFrame {
  Eigen::Vector3d origin, u, v, n;

  PlaneFrame(const core::Plane& plane, const Eigen::Vector3d& anchor)
      : origin(plane.project(anchor)), n(plane.normal.normalized()) {
    // Any direction not parallel to n gives u; the least-aligned axis is the best conditioned.
    Eigen::Index axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    u = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
    v = n.cross(u);
  }
  [[nodiscard]] Eigen::Vector2d to_2d(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return {d.dot(u), d.dot(v)};
  }
  [[nodiscard]] Eigen::Vector3d to_3d(const Eigen::Vector2d& q) const { return origin + q.x() * u + q.y() * v; }
};

}  // namespace wsm::planes
