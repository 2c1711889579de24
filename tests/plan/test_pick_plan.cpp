// SPDX-License-Identifier: BSD-3-Clause
// The pick plan of seed 000 Fig. 10 on simulated tables with the built-in arm, checked against
// the simulator's ground truth by an independent dense test (support/plan_eval.h): every
// returned path clear of the true meshes, straight lines straight, the grasp where the
// accessibility analysis put it.
#include <gtest/gtest.h>

#include "support/plan_eval.h"
#include "support/test_support.h"
#include "wsm/plan/pick_task.h"
#include "wsm/recognize/planned_grasps.h"
#include "wsm/robot/kinematics.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/scene_writer.h"

namespace wsm::plan {
namespace {

struct SimCase {
  sim::Scene scene;
  scene::WorkspaceModel model;
  std::size_t target = 0;
};

SimCase sim_case(std::uint64_t seed, const test::ScratchDir& dir) {
  SimCase c;
  c.scene = sim::generate_scene({.seed = seed, .known_objects = 3, .clutter_objects = 3});
  sim::write_sim_output(dir.path() / std::to_string(seed), c.scene, {}, {});
  c.model = scene::load_sim_ground_truth(dir.path() / std::to_string(seed));
  for (std::size_t i = 0; i < c.model.objects.size(); ++i) {
    if (c.model.objects[i].target) c.target = i;
  }
  return c;
}

TEST(PickPlan, BuiltinArmPicksSimTargets) {
  const test::ScratchDir dir;
  render::Renderer renderer;
  const robot::RobotModel arm = robot::RobotModel::builtin();
  int ok = 0, n = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const SimCase c = sim_case(seed, dir);
    const core::Pose T_world_base = base_beside_table(c.model, c.target);
    const Eigen::VectorXd start = arm.reference_configuration();
    const PickTaskResult r = run_pick_task(renderer, c.model, c.target, arm, T_world_base, start);
    ++n;
    std::printf("access: %s %s\n", std::string(core::to_string(r.access.status.code)).c_str(), r.access.status.detail.c_str());
    std::printf("seed %d: %s %s; grasps %zu tried %d, planner %d, ik %d, %.1f ms (verify %.1f), access %.1f ms world %.1f ms (%zu cells)\n",
                static_cast<int>(seed), std::string(to_string(r.plan.status)).c_str(), r.plan.detail.c_str(), r.access.grasps.size(),
                r.plan.grasps_tried, r.plan.planner_calls, r.plan.ik_calls, r.plan.planning_ms, r.plan.verify_ms, r.access_ms,
                r.world_ms, r.world.cell_boxes);
    if (r.plan.status != PickStatus::ok) continue;
    ++ok;
    const test::PlanCheck check = test::check_plan_against_truth(c.scene, arm, T_world_base, r.plan);
    EXPECT_EQ(check.collisions, 0) << "seed " << seed << ": " << check.first;
  }
  EXPECT_GE(ok, 4) << "of " << n;
}

// The same tables with the target's planned grasps, planned on its model as `wsm db build`
// plans them (seed 002 §IV-C): the analysis tests those instead of sampling (falling back to
// samples when none survives), the planner tries them in its order, and every plan found is
// checked against the truth as above; the chosen grasp is exactly a planned one.
TEST(PickPlan, BuiltinArmPicksSimTargetsWithPlannedGrasps) {
  const test::ScratchDir dir;
  render::Renderer renderer;
  const robot::RobotModel arm = robot::RobotModel::builtin();
  int ok = 0, planned_ok = 0, n = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    SimCase c = sim_case(seed, dir);
    scene::ModelObject& t = c.model.objects[c.target];
    recognize::GraspPlanParams gp;
    gp.hand.max_opening_m = recognize::BuildParams{}.gripper_max_opening_m;
    t.grasps = recognize::plan_object_grasps(t.mesh, gp);
    const core::Pose T_world_base = base_beside_table(c.model, c.target);
    const Eigen::VectorXd start = arm.reference_configuration();
    const PickTaskResult r = run_pick_task(renderer, c.model, c.target, arm, T_world_base, start);
    ++n;
    const access::AccessResult& a = r.access;
    std::printf("seed %d %s: %zu planned, %d accepted, %d not accessible, %d colliding, %d palm; source %s, %zu grasps; "
                "%s %s; tried %d, access %.1f ms, plan %.1f ms\n",
                static_cast<int>(seed), t.name.c_str(), t.grasps.size(), a.planned_count(access::PlannedGraspStatus::accepted),
                a.planned_count(access::PlannedGraspStatus::not_accessible),
                a.planned_count(access::PlannedGraspStatus::collides),
                a.planned_count(access::PlannedGraspStatus::palm_meets_target), std::string(access::to_string(a.grasp_source)).c_str(),
                a.grasps.size(), std::string(to_string(r.plan.status)).c_str(), r.plan.detail.c_str(), r.plan.grasps_tried,
                r.access_ms, r.plan.planning_ms);
    if (r.plan.status != PickStatus::ok) continue;
    ++ok;
    const test::PlanCheck check = test::check_plan_against_truth(c.scene, arm, T_world_base, r.plan);
    EXPECT_EQ(check.collisions, 0) << "seed " << seed << ": " << check.first;
    const access::GraspCandidate& g = r.plan.candidate;
    EXPECT_EQ(g.planned, a.grasp_source == access::GraspSource::planned) << "seed " << seed;
    if (g.planned) {
      ++planned_ok;
      const core::Pose T = t.T_world_object * t.grasps[static_cast<std::size_t>(g.planned_index)].T_object_gripper;
      EXPECT_LT((g.T_world_grasp.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12) << "seed " << seed;
    }
  }
  EXPECT_GE(ok, 4) << "of " << n;
  EXPECT_GE(planned_ok, 3) << "of " << ok;
}

}  // namespace
}  // namespace wsm::plan
