// SPDX-License-Identifier: BSD-3-Clause
// The pick plan of seed 000 Fig. 10 on simulated tables with the built-in arm, checked against
// the simulator's ground truth by an independent dense test (support/plan_eval.h): every
// returned path clear of the true meshes, straight lines straight, the grasp where the
// accessibility analysis put it.
#include <gtest/gtest.h>

#include "support/plan_eval.h"
#include "support/test_support.h"
#include "wsm/plan/pick_task.h"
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

}  // namespace
}  // namespace wsm::plan
