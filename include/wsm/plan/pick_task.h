// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The whole reach of seed 000 §4 for one target: the accessibility analysis with the robot's
// own hand, the collision world, and the pick plan; what `wsm plan` and the demo run.
#include <Eigen/Core>

#include "wsm/access/accessibility.h"
#include "wsm/plan/arm_checker.h"
#include "wsm/plan/collision_world.h"
#include "wsm/plan/export.h"
#include "wsm/plan/pick_plan.h"
#include "wsm/render/renderer.h"
#include "wsm/robot/robot_model.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::plan {

struct PickTaskParams {
  /// The analysis' gripper is the robot's hand (RobotModel::gripper_mesh_tcp) unless a mesh is
  /// given here, its stroke and finger length the hand's; robot_base is the base's position.
  access::AccessParams access{};
  PickParams pick{};
  ArmCheckParams arm{};
  double plane_thickness_m = 0.03;  ///< of the planes' slabs, for the analysis and the world alike
};

struct PickTaskResult {
  access::AccessResult access;
  PickPlan plan;
  WorldSize world;
  double access_ms = 0;  ///< the accessibility analysis
  double world_ms = 0;   ///< building the collision world
};

/// Analyses access to model.objects[target] (access::analyze_access; with pick.use_access =
/// false, the database's grasps unranked instead) and plans its pick from `start` for `robot`
/// standing at `T_world_base`. The collision world takes its obstacle policy (unknown space,
/// target margins) and locality sphere from the analysis, so that both see the same
/// obstacles. Throws as the functions it calls.
[[nodiscard]] WSM_PLAN_EXPORT PickTaskResult run_pick_task(render::Renderer& renderer, const scene::WorkspaceModel& model,
                                                           std::size_t target, const robot::RobotModel& robot,
                                                           const core::Pose& T_world_base, const Eigen::VectorXd& start,
                                                           const PickTaskParams& params = {});

/// Where to stand the robot when the user does not say: beside the edge of the plane named
/// "table" (or the bounded horizontal plane nearest below the target's centre) nearest the target, at least
/// `setback_m` outside it and `reach_distance_m` from the target horizontally (an arm reaching
/// right beside its base must fold onto itself), at the table's height, facing the target (+x
/// of the base toward it). Without such a plane, `reach_distance_m` from the target toward −y
/// at the target's base height. Throws std::invalid_argument for a bad target index.
[[nodiscard]] WSM_PLAN_EXPORT core::Pose base_beside_table(const scene::WorkspaceModel& model, std::size_t target,
                                                           double setback_m = 0.05, double reach_distance_m = 0.5);

}  // namespace wsm::plan
