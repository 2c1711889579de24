// SPDX-License-Identifier: BSD-3-Clause
// A robot's own gripper as the grasp planner's hand (issue 13), checked against the gripper's
// stroke and against analytic grasps of boxes.
#include "wsm/robot/grasp_hand.h"

#include <gtest/gtest.h>

#include "robot_test_util.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/grasp/mesh_grasp.h"
#include "wsm/grasp/primitives.h"

namespace wsm::robot {
namespace {

grasp::Primitive cube(double edge) {
  grasp::Primitive p;
  p.size.setConstant(edge);
  return p;
}

// Two fingers facing each other across the TCP's y, the stroke between their pads.
void expect_parallel_gripper(const grasp::Hand& hand, double stroke_m) {
  ASSERT_EQ(hand.fingers.size(), 2U);
  ASSERT_EQ(hand.preshapes.size(), 1U);
  const grasp::Preshape& p = hand.preshapes.front();
  const Eigen::Vector3d y0 = p.T_hand_finger[0].linear().col(1), y1 = p.T_hand_finger[1].linear().col(1);
  EXPECT_NEAR(y0.dot(y1), -1.0, 1e-9);                 // closing toward each other
  EXPECT_NEAR(std::abs(y0.y()), 1.0, 1e-9);            // across the TCP's y
  const double gap = std::abs(p.T_hand_finger[0].translation().y() - p.T_hand_finger[1].translation().y());
  EXPECT_NEAR(gap, stroke_m, 1e-3);
  EXPECT_NEAR(hand.fingers[0].max_travel_m + hand.fingers[1].max_travel_m, gap, 1e-9);  // they meet in the middle
  for (const grasp::HandBox& b : hand.palm) {
    EXPECT_LE(b.T_hand_box.translation().z() + 0.5 * b.size_m.z(), 1e-9);  // the palm behind the hand's origin
  }
}

// The hand grasps a cube narrower than its stroke with the cube's width between the pads, in
// force closure, and nothing wider than the stroke.
void expect_grasps_cubes(const grasp::Hand& hand, double stroke_m) {
  const double edge = 0.5 * stroke_m;
  const grasp::MeshGraspPlan plan = grasp::plan_mesh_grasps(core::make_box(Eigen::Vector3d::Constant(edge)), {cube(edge)}, hand);
  ASSERT_FALSE(plan.grasps.empty());
  EXPECT_GT(plan.force_closure, 0U);
  const grasp::MeshGrasp& best = plan.grasps.front();
  EXPECT_TRUE(best.quality.force_closure);
  ASSERT_EQ(best.contacts.size(), 2U);
  EXPECT_NEAR((best.contacts[0].point - best.contacts[1].point).norm(), edge, 2e-3);
  const double wide = 1.3 * stroke_m;
  EXPECT_TRUE(grasp::plan_mesh_grasps(core::make_box(Eigen::Vector3d::Constant(wide)), {cube(wide)}, hand).grasps.empty());
}

TEST(GraspHand, TheBuiltinArmsGripper) {
  const RobotModel m = RobotModel::builtin();
  const grasp::Hand hand = grasp_hand(m);
  EXPECT_EQ(hand.name, "wsm_arm");
  expect_parallel_gripper(hand, m.gripper().max_opening_m);
  expect_grasps_cubes(hand, m.gripper().max_opening_m);
}

TEST(GraspHand, ThePandasHandFromItsUrdf) {
  WSM_REQUIRE_DATA(urdf, robot_test::kPandaUrdf);
  const RobotModel m = RobotModel::load_urdf(urdf);
  const grasp::Hand hand = grasp_hand(m);
  EXPECT_EQ(hand.name, "panda");
  // Drake's Panda bounds each finger by spheres of r 12 mm, the innermost 7 mm inside the finger
  // frame, which the open joint puts 40 mm off the midplane: 2 x (40 + 7 - 12) mm between the
  // collision pads (the real hand's 80 mm stroke, less the spheres' bulge past its flat pads).
  expect_parallel_gripper(hand, 2 * (0.04 + 0.007 - 0.012));
  expect_grasps_cubes(hand, 2 * (0.04 + 0.007 - 0.012));
}

TEST(GraspHand, ARobotWithoutAGripperIsRefused) {
  const std::string xml = R"(<robot name="stick"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  const RobotModel m = RobotModel::parse_urdf(xml, {});
  EXPECT_THROW_WITH(grasp_hand(m), std::invalid_argument, "robot 'stick' has no parallel gripper");
}

}  // namespace
}  // namespace wsm::robot
