// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Collision shapes as FCL geometry, with bounding spheres for cheap rejection, and the
// shape-against-shape and link-against-link tests that the self-collision checker and the
// arm planner (seed 000 §4.4) build on.

#include <fcl/geometry/collision_geometry.h>

#include <memory>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/robot/export.h"
#include "wsm/robot/robot_model.h"

namespace wsm::robot {

/// The FCL geometry of a shape, in the shape frame: sphere → fcl::Sphered, box → fcl::Boxd,
/// cylinder → fcl::Cylinderd (along z, centred, as URDF), mesh → fcl::BVHModel<fcl::OBBRSSd>
/// (a triangle soup: collisions are surface contacts; a small mesh fully inside another
/// shape is not reported). Throws std::invalid_argument for a non-positive or non-finite size
/// or an empty mesh.
[[nodiscard]] WSM_ROBOT_EXPORT std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(
    const CollisionShape& shape);

/// A shape ready for collision tests: its FCL geometry, where it sits on the link, and a
/// bounding sphere in the link frame.
struct ShapeGeometry {
  std::shared_ptr<const fcl::CollisionGeometryd> geometry;
  core::Pose T_link_shape = core::Pose::Identity();
  ShapeKind kind = ShapeKind::sphere;
  Eigen::Vector3d centre_link = Eigen::Vector3d::Zero();  ///< bounding sphere centre
  double radius_m = 0;  ///< bounding sphere radius (exact for spheres)
};

/// All shapes of one link, with a bounding sphere around them (link frame). Empty for links
/// without shapes.
struct LinkGeometry {
  std::vector<ShapeGeometry> shapes;
  Eigen::Vector3d centre_link = Eigen::Vector3d::Zero();
  double radius_m = 0;
  [[nodiscard]] bool empty() const { return shapes.empty(); }
};

/// Geometry of one link's shapes. Throws as make_fcl_geometry.
[[nodiscard]] WSM_ROBOT_EXPORT LinkGeometry make_link_geometry(const RobotLink& link);

/// make_link_geometry for every link, in the order given (RobotModel::links()).
[[nodiscard]] WSM_ROBOT_EXPORT std::vector<LinkGeometry> make_link_geometries(
    const std::vector<RobotLink>& links);

/// True when the two shapes, placed at T_base_a · T_link_shape and T_base_b · T_link_shape,
/// intersect: bounding spheres first, sphere pairs exactly, the rest by fcl::collide. Thread-safe.
[[nodiscard]] WSM_ROBOT_EXPORT bool shapes_collide(const ShapeGeometry& a,
                                                   const core::Pose& T_base_a,
                                                   const ShapeGeometry& b,
                                                   const core::Pose& T_base_b);

/// True when any shape of `a` at pose T_base_a intersects any shape of `b` at T_base_b (the
/// links' bounding spheres first). Thread-safe.
[[nodiscard]] WSM_ROBOT_EXPORT bool links_collide(const LinkGeometry& a, const core::Pose& T_base_a,
                                                  const LinkGeometry& b,
                                                  const core::Pose& T_base_b);

}  // namespace wsm::robot
