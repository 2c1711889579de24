// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The pick plan of seed 000 Fig. 10: start → access pose (planner) → grasp pose (straight line)
// → removal pose (straight line, the target in the hand) → goal (planner), trying the grasps
// of the accessibility analysis best first; and the seed's baseline "without accessibility
// analysis" (Table 2): start → grasp directly, for the database grasps in order.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/access/accessibility.h"
#include "wsm/plan/arm_checker.h"
#include "wsm/plan/export.h"
#include "wsm/plan/joint_planner.h"
#include "wsm/robot/kinematics.h"

namespace wsm::plan {

struct PickParams {
  JointPlanParams planner{};
  robot::IkParams ik{};
  /// Cartesian step of the straight lines (each step solved by IK from the previous one).
  double linear_step_m = 0.02;
  /// Largest joint change between two steps of a straight line: more means the IK jumped to
  /// another branch, and the arm would not follow the line.
  double max_joint_step_rad = 0.25;
  /// The removal line ends this much above the removal pose (world +z), so that the target
  /// leaves its support: along a horizontal direction it would otherwise slide on the table.
  double lift_m = 0.02;
  /// The access and removal poses stand at most this far from the grasp on their line (the
  /// analysis puts them where the line leaves the locality sphere, up to 0.6 m out, often out
  /// of reach): the rest of the line is free space, which the planner crosses as well.
  double max_approach_m = 0.25;
  /// IK attempts from random starts when the solution nearest the start is in collision.
  int ik_retries = 8;
  int max_grasps = 20;  ///< grasps tried, best first
  /// true: the access → grasp → removal plan over the ranked grasps; false: the baseline,
  /// start → grasp by the planner, then a straight lift, for the grasps in the given order.
  bool use_access = true;
  std::optional<Eigen::VectorXd> goal{};  ///< the goal configuration; unset: back to the start
  void validate(const char* where) const;
};

enum class PickStatus {
  ok,
  start_invalid,       ///< the start is outside the limits or in collision
  goal_invalid,        ///< the goal is outside the limits or in collision
  target_in_obstacle,  ///< the target overlaps another object or occupied space
  no_grasp,            ///< there are no grasps to try
  unreachable,         ///< no grasp's poses have an IK solution
  no_path,             ///< no grasp led to a whole plan
};
[[nodiscard]] WSM_PLAN_EXPORT std::string_view to_string(PickStatus status);

/// One piece of the plan.
struct PlanSegment {
  enum class Kind { free, linear };
  Kind kind = Kind::free;
  std::string name;                        ///< "start-access", "access-grasp", "grasp-removal", "removal-goal"
  std::vector<Eigen::VectorXd> waypoints;  ///< joint configurations, first to last
  bool holding = false;                    ///< the target is in the hand
  double planning_ms = 0;                  ///< IK, planner and checks for this segment
};

struct PickPlan {
  PickStatus status = PickStatus::no_path;
  std::string detail;
  std::vector<PlanSegment> segments;
  int grasp = -1;                     ///< index into the grasps given
  access::GraspCandidate candidate;   ///< that grasp
  int grasps_tried = 0;
  int planner_calls = 0;
  int ik_calls = 0;
  double planning_ms = 0;             ///< everything, checks included
  double verify_ms = 0;               ///< of that, the exact checks
};

/// Plans the pick of model.objects[target] for the arm of `checker` from `start`. The grasps
/// (best first, from access::analyze_access; in database order for the baseline) give the
/// grasp, access and removal poses of the gripper (TCP) in the world frame; each is tried in
/// turn (up to max_grasps), cheapest tests first: IK of its access and grasp poses (and of the
/// pose turned by π about the approach, which the jaws allow), the straight lines, then the
/// planner. The checker's world must exclude nothing: the target is left out only on the
/// final approach and rides in the hand from the grasp on. Throws std::invalid_argument for
/// bad parameters, a start or goal of the wrong size, or a bad target index.
[[nodiscard]] WSM_PLAN_EXPORT PickPlan plan_pick(const ArmChecker& checker, const scene::WorkspaceModel& model,
                                                 std::size_t target, const std::vector<access::GraspCandidate>& grasps,
                                                 const Eigen::VectorXd& start, const PickParams& params = {});

}  // namespace wsm::plan
