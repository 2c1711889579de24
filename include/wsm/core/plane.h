// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "wsm/core/export.h"

namespace wsm::core {

/// Where a plane's measured points lie on it (filled by the planes module): the 2D oriented
/// bounding box of the inliers from their covariance (seed 001 §III) and their convex hull.
struct PlaneBounds {
  /// Frame of the box in the cloud's frame: origin at the box centre, x along the inliers'
  /// major axis, z along the plane normal.
  Eigen::Isometry3d T_frame_box = Eigen::Isometry3d::Identity();
  /// Half extents of the box along its x and y axes, metres.
  Eigen::Vector2d half_extents_m = Eigen::Vector2d::Zero();
  /// Convex hull of the inliers projected on the plane, in the cloud's frame, counter-clockwise
  /// seen from the side the normal points to.
  std::vector<Eigen::Vector3d> hull;
  double area_m2 = 0;  ///< area of the hull polygon
};

/// An infinite plane n·x + d = 0 with unit normal n, plus optional bounds.
struct WSM_CORE_EXPORT Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;  ///< d, metres
  PlaneBounds bounds;
  bool has_bounds = false;

  /// The plane through `point` with normal `normal` (normalised here). Throws
  /// std::invalid_argument when the normal is zero or anything is not finite.
  [[nodiscard]] static Plane from_point_normal(const Eigen::Vector3d& point,
                                               const Eigen::Vector3d& normal);

  /// Signed distance of `p` from the plane, positive on the side the normal points to.
  [[nodiscard]] double signed_distance(const Eigen::Vector3d& p) const {
    return normal.dot(p) + offset;
  }

  /// Orthogonal projection of `p` onto the plane.
  [[nodiscard]] Eigen::Vector3d project(const Eigen::Vector3d& p) const {
    return p - signed_distance(p) * normal;
  }

  /// The same plane with its normal turned to face `viewpoint` (so that the viewpoint has a
  /// positive signed distance); resolves the sign ambiguity of fitted planes. When it turns,
  /// the bounds turn with it: the hull's order is reversed (counter-clockwise seen from the new
  /// normal's side) and the box frame turned half about its x (z along the new normal).
  [[nodiscard]] Plane oriented_towards(const Eigen::Vector3d& viewpoint) const;
};

}  // namespace wsm::core
