// SPDX-License-Identifier: BSD-3-Clause
// The grasp database's planned grasps (seed 002 §IV-C) against the analytic answer of a box.
#include "wsm/recognize/planned_grasps.h"

#include <gtest/gtest.h>

#include <cmath>

#include "wsm/core/mesh_primitives.h"

namespace wsm::recognize {
namespace {

TEST(PlannedGrasps, ACrackerBoxIsGraspedAcrossItsThinSideWithTheFingertipsInside) {
  // 0.16 x 0.06 x 0.21 m centred at the origin: only the 6 cm side fits the 8.5 cm jaws.
  const Eigen::Vector3d size(0.16, 0.06, 0.21);
  GraspPlanParams params;
  params.hand.max_opening_m = 0.085;
  std::vector<grasp::Primitive> primitives;
  const std::vector<Grasp> grasps = plan_object_grasps(core::make_box(size), params, &primitives);
  ASSERT_FALSE(primitives.empty());
  EXPECT_EQ(primitives.front().type, grasp::PrimitiveType::box);
  ASSERT_FALSE(grasps.empty());
  EXPECT_LE(grasps.size(), params.max_grasps);
  EXPECT_DOUBLE_EQ(grasps.front().quality, 1.0);
  for (std::size_t k = 0; k < grasps.size(); ++k) {
    const Grasp& g = grasps[k];
    SCOPED_TRACE(k);
    EXPECT_TRUE(g.force_closure);
    EXPECT_GT(g.epsilon, 0);
    EXPECT_GT(g.volume, 0);
    EXPECT_EQ(g.preshape, "pinch-box-face");
    EXPECT_NEAR(g.width_m, 0.06, 0.003);
    if (k > 0) {
      EXPECT_LE(g.epsilon, grasps[k - 1].epsilon + 1e-12);
    }
    EXPECT_NEAR(g.quality, g.epsilon / grasps.front().epsilon, 1e-12);
    // The closing axis runs along the box's y (its 6 cm side), the approach across x or z.
    const Eigen::Vector3d y = g.T_object_gripper.linear().col(1), z = g.T_object_gripper.linear().col(2);
    EXPECT_NEAR(std::abs(y.y()), 1.0, 0.02);
    EXPECT_NEAR(z.y(), 0.0, 0.02);
    // The fingertips (the gripper origin) sit a whole pad inside the face the palm approaches.
    const Eigen::Vector3d tip = g.T_object_gripper.translation();
    const double half_along = 0.5 * std::abs(z.dot(size));
    EXPECT_NEAR(-z.dot(tip), half_along - params.hand.pad_depth_m, 0.003);
  }
}

TEST(PlannedGrasps, ABoxWiderThanTheJawsEverywhereHasNone) {
  EXPECT_TRUE(plan_object_grasps(core::make_box({0.2, 0.2, 0.2})).empty());
}

TEST(PlannedGrasps, BadInputsAreRejected) {
  EXPECT_THROW((void)plan_object_grasps(core::Mesh{}), std::invalid_argument);
  GraspPlanParams params;
  params.max_grasps = 0;
  EXPECT_THROW((void)plan_object_grasps(core::make_box({0.05, 0.05, 0.05}), params), std::invalid_argument);
  params = {};
  params.hand.max_opening_m = std::nan("");
  grasp::Primitive box;
  box.size = {0.05, 0.05, 0.05};
  EXPECT_THROW((void)grasps_on_primitive(box, params), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::recognize

namespace wsm::recognize {
namespace {

TEST(PlannedGrasps, TheFastPathKeepsTheGraspsAcrossTheNarrowSideWithAnEpsilonAFewPercentLower) {
  grasp::Primitive box;  // a cracker box's bounding volume
  box.size = {0.16, 0.06, 0.21};
  const std::vector<Grasp> full = grasps_on_primitive(box);
  const std::vector<Grasp> fast = grasps_on_primitive(box, fast_grasp_params());
  ASSERT_FALSE(fast.empty());
  ASSERT_FALSE(full.empty());
  EXPECT_LT(fast.size(), full.size());  // one position per edge, not three
  for (const Grasp& g : fast) {
    EXPECT_TRUE(g.force_closure);
    EXPECT_NEAR(g.width_m, 0.06, 1e-9);
  }
  // The 4-edge pyramid lies inside the 8-edge one: never a larger epsilon, and close to it.
  EXPECT_LE(fast.front().epsilon, full.front().epsilon + 1e-12);
  EXPECT_GT(fast.front().epsilon, 0.9 * full.front().epsilon);
}

}  // namespace
}  // namespace wsm::recognize
