// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Whether the arm, at a configuration or along a motion, is clear of the workspace model and
// of itself: the state validity of the planner and the check of every path wsm returns.
#include <fcl/fcl.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/plan/collision_world.h"
#include "wsm/plan/export.h"
#include "wsm/robot/robot_model.h"

namespace wsm::plan {

/// An object held in the gripper (the target once grasped, seed 000 Fig. 10 "removal").
struct WSM_PLAN_EXPORT HeldObject {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  std::shared_ptr<fcl::CollisionGeometryd> box;  ///< its bounding box, centred at T_object_box
  core::Pose T_object_box = core::Pose::Identity();
  core::Pose T_tcp_object = core::Pose::Identity();
  double radius_m = 0;  ///< of the bounding sphere about the object's origin

  /// The mesh (object frame) held at `T_tcp_object`. Throws std::invalid_argument for an empty
  /// mesh or a pose that is not rigid.
  [[nodiscard]] static HeldObject from_mesh(const core::Mesh& mesh, const core::Pose& T_tcp_object);
};

/// What a state is checked against.
struct CheckMode {
  bool with_target = true;            ///< false on the final straight approach (the target is what the hand goes to)
  const HeldObject* held = nullptr;   ///< the object in the hand, checked against the world and the arm
  bool held_touches_planes = false;   ///< the held object may touch the planes (leaving its support)
};

/// Why a state is not valid.
struct StateCollision {
  enum class Kind { none, joint_limits, self, world, held };
  Kind kind = Kind::none;
  std::string what;  ///< e.g. "link panda_link3 touches table"
};

struct ArmCheckParams {
  bool self_collision = true;
  /// clearance() measures distances up to this far only (beyond it, a bounding sphere grown
  /// by it touching nothing is proof enough, and far cheaper than a distance query).
  double clearance_cap_m = 0.05;
};

/// The arm (a robot::RobotModel with its base at `T_world_base`) against a CollisionWorld.
/// Links rigidly fixed to the base (the mounting) are not checked against the world: they
/// stand where the robot was placed. Each link is first tested by its bounding sphere, its
/// shapes only when that sphere touches something.
///
/// Not thread-safe: it keeps the link poses and FCL objects of the last query (one checker
/// per planning thread; the world and the robot are shared).
class WSM_PLAN_EXPORT ArmChecker {
 public:
  ArmChecker(const robot::RobotModel& robot, const CollisionWorld& world, const core::Pose& T_world_base,
             const ArmCheckParams& params = {});
  ~ArmChecker();
  ArmChecker(ArmChecker&&) noexcept;
  ArmChecker& operator=(ArmChecker&&) noexcept;

  /// True when q is within the joint limits and the arm (and the held object) touches neither
  /// the world nor itself. `why` (optional) receives the first reason found.
  [[nodiscard]] bool valid(const Eigen::VectorXd& q, const CheckMode& mode, StateCollision* why = nullptr) const;

  /// A lower bound on the distance between the arm (and the held object) and the world at q,
  /// at most ArmCheckParams::clearance_cap_m; ≤ 0 on contact. Self-distance is not included.
  [[nodiscard]] double clearance(const Eigen::VectorXd& q, const CheckMode& mode) const;

  /// An upper bound on how far any point of the arm (and of the held object) moves when the
  /// configuration goes in a straight joint-space line from qa to qb: Σ_i r_i·|qb_i − qa_i|,
  /// with r_i the farthest any point beyond joint i can be from its axis (1 for a prismatic
  /// joint). What makes the dense checks of a motion exact (plan/motion_check.h).
  [[nodiscard]] double displacement_bound(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                          const CheckMode& mode) const;

  /// A sphere (world frame) the TCP never leaves: centred on the first joint's axis point,
  /// of radius the chain's length from there to the TCP. Poses outside it are unreachable.
  [[nodiscard]] const Eigen::Vector3d& reach_centre() const;
  [[nodiscard]] double reach_radius_m() const;

  /// The TCP in the world frame at q.
  [[nodiscard]] core::Pose tcp_world(const Eigen::VectorXd& q) const;

  [[nodiscard]] const robot::RobotModel& robot() const;
  [[nodiscard]] const CollisionWorld& world() const;
  [[nodiscard]] const core::Pose& T_world_base() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::plan
