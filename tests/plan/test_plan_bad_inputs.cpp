// SPDX-License-Identifier: BSD-3-Clause
// The pick plan on a hand-made table: a 5 × 5 × 10 cm box standing 0.45 m in front of the
// built-in arm's base. Every early answer (start or goal invalid, the target inside another
// object, out of reach, no grasps, bad arguments) on its own cause, and the whole plan of
// run_pick_task with its straight lines checked against the line between their ends and its
// grasp against the analysis' grasp pose.
#include <gtest/gtest.h>

#include <cmath>

#include "plan/plan_scenes.h"
#include "support/test_support.h"
#include "wsm/plan/pick_task.h"
#include "wsm/render/renderer.h"

namespace wsm::plan {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kTableZ = 0.74;
// The base at the table's −x edge, at its height, facing +x; the target 0.45 m in front.
const core::Pose kBase = test::pose_at(Vector3d(-0.55, 0, kTableZ));
const Vector3d kTargetCentre(-0.10, 0, kTableZ + 0.05);

scene::WorkspaceModel table_scene() {
  scene::WorkspaceModel m;
  m.planes.push_back({"table", test::table_plane(kTableZ, -0.5, 0.5, -0.5, 0.5)});
  scene::ModelObject t = test::box_object(1, "target", Vector3d(0.05, 0.05, 0.10), test::pose_at(kTargetCentre));
  t.target = true;
  m.objects.push_back(t);
  return m;
}

// A top-down grasp of the target: approach (TCP z) along −z, the jaws closing across y, the
// fingertips 3 cm below its top; access and removal 0.2 m above.
access::GraspCandidate top_grasp() {
  access::GraspCandidate g;
  Eigen::Matrix3d R;
  R.col(0) = Vector3d(-1, 0, 0);
  R.col(1) = Vector3d(0, 1, 0);
  R.col(2) = Vector3d(0, 0, -1);
  g.T_world_grasp.linear() = R;
  g.T_world_grasp.translation() = kTargetCentre + Vector3d(0, 0, 0.05 - 0.03);
  g.T_world_access = g.T_world_grasp;
  g.T_world_access.translation().z() += 0.2;
  g.T_world_removal = g.T_world_access;
  g.score = 1;
  return g;
}

// Distance of p from the line through a and b.
double off_line(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  if (d.norm() < 1e-12) return (p - a).norm();
  return (p - a).cross(d).norm() / d.norm();
}

// Rotation angle between two rotations, the jaws' π flip about the approach (TCP z) allowed.
double grasp_angle(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_grasp) {
  const Eigen::Matrix3d flip = Eigen::AngleAxisd(M_PI, Vector3d::UnitZ()).toRotationMatrix();
  const double a = Eigen::AngleAxisd(R_grasp.transpose() * R).angle();
  const double b = Eigen::AngleAxisd((R_grasp * flip).transpose() * R).angle();
  return std::min(a, b);
}

class PickInputs : public ::testing::Test {
 protected:
  const robot::RobotModel arm = robot::RobotModel::builtin();
  const VectorXd start = arm.reference_configuration();
  const octree::LocalitySphere sphere{kTargetCentre, 0.3};

  [[nodiscard]] PickPlan plan(const scene::WorkspaceModel& m, const core::Pose& T_world_base,
                              const std::vector<access::GraspCandidate>& grasps, const VectorXd& q0,
                              const PickParams& params = {}) const {
    const CollisionWorld world(m, 0, sphere);
    const ArmChecker checker(arm, world, T_world_base);
    return plan_pick(checker, m, 0, grasps, q0, params);
  }
};

TEST_F(PickInputs, StartInCollision) {
  // A slab through the elbow of the upright arm (joint 4 is 0.78 above the base), wider than
  // the links: they cross its faces.
  scene::WorkspaceModel m = table_scene();
  m.objects.push_back(test::box_object(2, "shelf", Vector3d(0.3, 0.3, 0.05), kBase * test::pose_at(Vector3d(0, 0, 0.78))));
  const PickPlan p = plan(m, kBase, {top_grasp()}, start);
  EXPECT_EQ(p.status, PickStatus::start_invalid);
  EXPECT_NE(p.detail.find("the start is in collision: link wsm_link_"), std::string::npos) << p.detail;
  EXPECT_NE(p.detail.find("object 2 (shelf)"), std::string::npos) << p.detail;
  EXPECT_TRUE(p.segments.empty());
  EXPECT_EQ(p.grasps_tried, 0);

  VectorXd beyond = start;
  beyond[5] = arm.lower()[5] - 0.01;
  const PickPlan q = plan(table_scene(), kBase, {top_grasp()}, beyond);
  EXPECT_EQ(q.status, PickStatus::start_invalid);
  EXPECT_NE(q.detail.find("limits"), std::string::npos) << q.detail;
  EXPECT_EQ(to_string(PickStatus::start_invalid), "start_invalid");
}

TEST_F(PickInputs, GoalInvalid) {
  PickParams params;
  VectorXd goal = start;
  goal[6] = arm.upper()[6] + 0.5;
  params.goal = goal;
  const PickPlan p = plan(table_scene(), kBase, {top_grasp()}, start, params);
  EXPECT_EQ(p.status, PickStatus::goal_invalid);
  EXPECT_NE(p.detail.find("limits"), std::string::npos) << p.detail;

  // The arm stretched toward the table and tipped 0.4 rad below the horizontal: its hand,
  // about 1 m out from the shoulder 0.36 above the table, is 0.4 m down: in the table.
  VectorXd down = test::stretched(0.0);
  down[1] = M_PI / 2 + 0.4;
  {
    const CollisionWorld world(table_scene(), 0, sphere);
    const ArmChecker checker(arm, world, kBase);
    StateCollision why;
    ASSERT_FALSE(checker.valid(down, {}, &why));
    ASSERT_NE(why.what.find("table"), std::string::npos) << why.what;
  }
  params.goal = down;
  const PickPlan q = plan(table_scene(), kBase, {top_grasp()}, start, params);
  EXPECT_EQ(q.status, PickStatus::goal_invalid);
  EXPECT_NE(q.detail.find("the goal is in collision"), std::string::npos) << q.detail;
  EXPECT_NE(q.detail.find("touches table"), std::string::npos) << q.detail;
}

TEST_F(PickInputs, TargetInsideAnotherObject) {
  // A 5 cm cube overlapping the target's +y face by 1 cm.
  scene::WorkspaceModel m = table_scene();
  m.objects.push_back(test::box_object(3, "neighbour", Vector3d::Constant(0.05), test::pose_at(kTargetCentre + Vector3d(0, 0.04, 0))));
  const PickPlan p = plan(m, kBase, {top_grasp()}, start);
  EXPECT_EQ(p.status, PickStatus::target_in_obstacle);
  EXPECT_EQ(p.detail, "the target overlaps object 3 (neighbour)");
  // 1 cm apart instead: no longer in an obstacle (the plan goes on, to find no grasps).
  m.objects[1].T_world_object = test::pose_at(kTargetCentre + Vector3d(0, 0.06, 0));
  EXPECT_EQ(plan(m, kBase, {}, start).status, PickStatus::no_grasp);
  // Occupied space around the target, outside its own box: an obstacle too.
  scene::WorkspaceModel cells = table_scene();
  cells.obstacles = test::tree_with_cells(0.02, octree::CellState::empty,
                                          {{kTargetCentre + Vector3d(0.035, 0.005, 0.005), 16, octree::CellState::occupied}});
  WorldParams tight;
  tight.target_margin_m = 0;  // the cell [−0.08, −0.06] sticks out of the box (x ≤ −0.075)
  const CollisionWorld world(cells, 0, sphere, tight);
  const ArmChecker checker(arm, world, kBase);
  const PickPlan c = plan_pick(checker, cells, 0, {top_grasp()}, start);
  EXPECT_EQ(c.status, PickStatus::target_in_obstacle);
  EXPECT_NE(c.detail.find("cell"), std::string::npos) << c.detail;
}

TEST_F(PickInputs, OutOfReach) {
  // The base 3 m from the target: the arm reaches about 1.3 m.
  const core::Pose far = test::pose_at(Vector3d(-3.1, 0, kTableZ));
  const PickPlan p = plan(table_scene(), far, {top_grasp(), top_grasp()}, start);
  EXPECT_EQ(p.status, PickStatus::unreachable);
  EXPECT_NE(p.detail.find("reach"), std::string::npos) << p.detail;
  EXPECT_EQ(p.grasps_tried, 2);
  EXPECT_EQ(p.planner_calls, 0);
  EXPECT_TRUE(p.segments.empty());
}

TEST_F(PickInputs, NoGrasps) {
  const PickPlan p = plan(table_scene(), kBase, {}, start);
  EXPECT_EQ(p.status, PickStatus::no_grasp);
  EXPECT_EQ(p.grasps_tried, 0);
  EXPECT_FALSE(p.detail.empty());
}

TEST_F(PickInputs, BadArgumentsThrow) {
  const scene::WorkspaceModel m = table_scene();
  const CollisionWorld world(m, 0, sphere);
  const ArmChecker checker(arm, world, kBase);
  EXPECT_THROW_WITH(plan_pick(checker, m, 0, {top_grasp()}, VectorXd::Zero(6)), std::invalid_argument,
                    "the start must have 7 finite joint values (got 6)");
  VectorXd nan = start;
  nan[0] = std::nan("");
  EXPECT_THROW_WITH(plan_pick(checker, m, 0, {top_grasp()}, nan), std::invalid_argument, "the start must have 7");
  PickParams p;
  p.goal = VectorXd::Zero(8);
  EXPECT_THROW_WITH(plan_pick(checker, m, 0, {top_grasp()}, start, p), std::invalid_argument, "the goal must have 7");
  EXPECT_THROW_WITH(plan_pick(checker, m, 1, {top_grasp()}, start), std::invalid_argument, "target=1");
  p = {};
  p.max_grasps = 0;
  EXPECT_THROW_WITH(plan_pick(checker, m, 0, {top_grasp()}, start, p), std::invalid_argument, "max_grasps");
  p = {};
  p.linear_step_m = 0;
  EXPECT_THROW_WITH(plan_pick(checker, m, 0, {top_grasp()}, start, p), std::invalid_argument, "linear_step_m");
  p = {};
  p.planner.planner = "dijkstra";
  EXPECT_THROW_WITH(plan_pick(checker, m, 0, {top_grasp()}, start, p), std::invalid_argument, "dijkstra");
  EXPECT_THROW_WITH(base_beside_table(m, 4), std::invalid_argument, "target=4");
}

// Checks the shape of a whole plan: segment names, kinds and holding flags, continuity, start
// and goal, straight TCP lines, and the grasp where the candidate puts it.
void expect_whole_plan(const ArmChecker& checker, const PickPlan& plan, const VectorXd& start) {
  ASSERT_EQ(plan.status, PickStatus::ok) << plan.detail;
  ASSERT_EQ(plan.segments.size(), 4u);
  const char* names[] = {"start-access", "access-grasp", "grasp-removal", "removal-goal"};
  const PlanSegment::Kind kinds[] = {PlanSegment::Kind::free, PlanSegment::Kind::linear, PlanSegment::Kind::linear,
                                     PlanSegment::Kind::free};
  const bool holding[] = {false, false, true, true};
  for (std::size_t i = 0; i < 4; ++i) {
    const PlanSegment& s = plan.segments[i];
    EXPECT_EQ(s.name, names[i]);
    EXPECT_EQ(s.kind, kinds[i]) << s.name;
    EXPECT_EQ(s.holding, holding[i]) << s.name;
    ASSERT_GE(s.waypoints.size(), 2u) << s.name;
    for (const VectorXd& q : s.waypoints) EXPECT_TRUE(checker.robot().within_limits(q)) << s.name;
    if (i > 0) {
      EXPECT_LT((s.waypoints.front() - plan.segments[i - 1].waypoints.back()).norm(), 1e-9) << s.name;
    }
  }
  EXPECT_LT((plan.segments.front().waypoints.front() - start).norm(), 1e-12);
  EXPECT_LT((plan.segments.back().waypoints.back() - start).norm(), 1e-12);  // back to the start

  // The straight lines: every waypoint's TCP within 2 mm of the line between the ends.
  for (std::size_t i = 1; i <= 2; ++i) {
    const PlanSegment& s = plan.segments[i];
    const Vector3d a = checker.tcp_world(s.waypoints.front()).translation();
    const Vector3d b = checker.tcp_world(s.waypoints.back()).translation();
    EXPECT_GT((b - a).norm(), 0.01) << s.name;
    for (const VectorXd& q : s.waypoints) {
      EXPECT_LT(off_line(checker.tcp_world(q).translation(), a, b), 0.002) << s.name;
    }
  }
  // The grasp: where the candidate puts the gripper, up to the jaws' flip.
  const core::Pose T = checker.tcp_world(plan.segments[1].waypoints.back());
  EXPECT_LT((T.translation() - plan.candidate.T_world_grasp.translation()).norm(), 0.001);
  EXPECT_LT(grasp_angle(T.linear(), plan.candidate.T_world_grasp.linear()), 0.01);
  // Removal: up and away from the grasp, by the lift at least.
  const Vector3d removal = checker.tcp_world(plan.segments[2].waypoints.back()).translation();
  EXPECT_GT(removal.z() - T.translation().z(), PickParams{}.lift_m - 1e-3);
}

TEST_F(PickInputs, TopGraspByHand) {
  // The hand-made top grasp: access 0.2 m above, down onto the box, up again with it.
  const scene::WorkspaceModel m = table_scene();
  const CollisionWorld world(m, 0, sphere);
  const ArmChecker checker(arm, world, kBase);
  const PickPlan p = plan_pick(checker, m, 0, {top_grasp()}, start);
  expect_whole_plan(checker, p, start);
  EXPECT_EQ(p.grasp, 0);
  // The access line runs straight down (the approach): the TCP stays above the grasp point.
  const Vector3d g = top_grasp().T_world_grasp.translation();
  for (const VectorXd& q : p.segments[1].waypoints) {
    const Vector3d t = checker.tcp_world(q).translation();
    EXPECT_LT((t - g).head<2>().norm(), 0.002);
  }
  EXPECT_NEAR(checker.tcp_world(p.segments[1].waypoints.front()).translation().z(), g.z() + 0.2, 1e-3);
}

TEST_F(PickInputs, RunPickTaskOnTheHandMadeTable) {
  render::Renderer renderer;
  const scene::WorkspaceModel m = table_scene();
  const PickTaskResult r = run_pick_task(renderer, m, 0, arm, kBase, start);
  ASSERT_FALSE(r.access.grasps.empty()) << r.access.status.detail;
  EXPECT_EQ(r.world.planes, 1u);
  EXPECT_EQ(r.world.objects, 0u);  // the target alone, kept apart
  // The same world for the checks here as the task's.
  WorldParams wp;
  const CollisionWorld world(m, 0, r.access.locality, wp);
  const ArmChecker checker(arm, world, kBase);
  expect_whole_plan(checker, r.plan, start);
  ASSERT_GE(r.plan.grasp, 0);
  const access::GraspCandidate& g = r.access.grasps[static_cast<std::size_t>(r.plan.grasp)];
  EXPECT_LT((g.T_world_grasp.matrix() - r.plan.candidate.T_world_grasp.matrix()).norm(), 1e-12);

  // Out of range: the analysis refuses it.
  EXPECT_THROW(run_pick_task(renderer, m, 3, arm, kBase, start), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::plan
