// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Self-collision of the arm: the model's self_collision_pairs() tested link against link.

#include <string>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/robot/export.h"
#include "wsm/robot/fcl_geometry.h"
#include "wsm/robot/robot_model.h"

namespace wsm::robot {

/// The first colliding pair of a self-collision check.
struct SelfCollision {
  bool collides = false;
  int link_a = -1, link_b = -1;  ///< indices into RobotModel::links(); -1 when free
  std::string name_a, name_b;    ///< link names; empty when free
};

/// Checks the link pairs of RobotModel::self_collision_pairs() for one configuration's link
/// poses (RobotModel::link_poses). Per pair: the links' bounding spheres, then shape against
/// shape (spheres exactly, others with FCL), stopping at the first contact. No broadphase: an
/// arm has a few dozen pairs. Immutable after construction, so `collides` may be called from
/// any number of threads at once.
class WSM_ROBOT_EXPORT SelfCollisionChecker {
 public:
  /// Builds the links' FCL geometry (BVHs for meshes). Throws as make_fcl_geometry.
  explicit SelfCollisionChecker(const RobotModel& model);

  /// True when some checked pair intersects. Throws std::invalid_argument when `link_poses`
  /// does not have one pose per link of the model.
  [[nodiscard]] bool collides(const std::vector<core::Pose>& link_poses) const;

  /// As collides, naming the first colliding pair (for error messages and tests).
  [[nodiscard]] SelfCollision first_collision(const std::vector<core::Pose>& link_poses) const;

  /// The links' geometry, in the order of RobotModel::links().
  [[nodiscard]] const std::vector<LinkGeometry>& link_geometries() const { return geometry_; }

 private:
  [[nodiscard]] int first_pair(const std::vector<core::Pose>& link_poses, const char* where) const;

  std::vector<LinkGeometry> geometry_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<std::string> names_;
};

}  // namespace wsm::robot
