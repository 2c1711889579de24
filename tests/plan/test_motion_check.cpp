// SPDX-License-Identifier: BSD-3-Clause
// The motion checks with the built-in arm stretched out horizontally and joint 1 sweeping it
// across a 4 mm wall: the exact check (conservative advancement) must catch the wall wherever
// it stands along the sweep; a dense independent sampling of the same line says where the arm
// first touches it.
#include <gtest/gtest.h>

#include "plan/plan_scenes.h"
#include "wsm/plan/motion_check.h"

namespace wsm::plan {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

const octree::LocalitySphere kSphere{};

// The first t (in steps of 1/4000) at which the arm is invalid along qa → qb, or 2.
double first_invalid(const ArmChecker& checker, const VectorXd& qa, const VectorXd& qb) {
  for (int k = 0; k <= 4000; ++k) {
    const double t = k / 4000.0;
    if (!checker.valid(qa + t * (qb - qa), {})) return t;
  }
  return 2;
}

class MotionCheck : public ::testing::Test {
 protected:
  const robot::RobotModel arm = robot::RobotModel::builtin();
  // Joint 1 at ∓0.6 rad: the arm 34° either side of the base's +x; a wall in y = 0 over
  // x in [0.3, 0.7] is 0.3·tan 0.6 − 0.075 ≈ 0.13 m from the nearest link at either end.
  const VectorXd qa = test::stretched(-0.6), qb = test::stretched(0.6);
};

TEST_F(MotionCheck, WallAcrossTheSweepIsCaught) {
  const CollisionWorld world(test::floor_and({test::thin_wall(1, 0.3, 0.7, 0.21, 0.51)}), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  StateCollision why;
  ASSERT_TRUE(checker.valid(qa, {}, &why)) << why.what;
  ASSERT_TRUE(checker.valid(qb, {}, &why)) << why.what;
  ASSERT_FALSE(checker.valid(test::stretched(0.0), {}));  // the wall is in the way
  const double t_contact = first_invalid(checker, qa, qb);
  ASSERT_LT(t_contact, 0.5);

  const MotionVerdict v = verify_motion(checker, {}, qa, qb);
  EXPECT_FALSE(v.ok);
  EXPECT_GT(v.t, 0.0);
  EXPECT_LE(v.t, t_contact);  // it stops at or before the first contact, never beyond it
  EXPECT_EQ(v.collision.kind, StateCollision::Kind::world);
  EXPECT_FALSE(v.collision.what.empty());
  EXPECT_GT(v.states, 1);
  EXPECT_FALSE(motion_valid(checker, {}, qa, qb));  // the default 1 cm step catches it too
  // Backwards likewise.
  const MotionVerdict back = verify_motion(checker, {}, qb, qa);
  EXPECT_FALSE(back.ok);
  EXPECT_LE(back.t, first_invalid(checker, qb, qa));
}

TEST_F(MotionCheck, WallOnlyTheFingertipsCrossIsCaught) {
  // The wall out where only the hand and fingers pass (x in [1.0, 1.2], 8 cm tall about the
  // arm's axis at z = 0.36): a coarse sampling of the sweep can step over it; the exact check
  // cannot.
  const CollisionWorld world(test::floor_and({test::thin_wall(1, 1.0, 1.2, 0.32, 0.40)}), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  ASSERT_TRUE(checker.valid(qa, {}));
  ASSERT_TRUE(checker.valid(qb, {}));
  const double t_contact = first_invalid(checker, qa, qb);
  ASSERT_LT(t_contact, 1.0) << "the fingertips must reach the wall";
  const MotionVerdict v = verify_motion(checker, {}, qa, qb);
  EXPECT_FALSE(v.ok);
  EXPECT_LE(v.t, t_contact);
  MotionCheckParams coarse;
  coarse.step_m = 0.3;
  // The exact check does not depend on the planner's step.
  EXPECT_FALSE(verify_motion(checker, {}, qa, qb, coarse).ok);
}

TEST_F(MotionCheck, FreeMotionVerifies) {
  const CollisionWorld world(test::floor_and({}), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  const MotionVerdict v = verify_motion(checker, {}, qa, qb);
  EXPECT_TRUE(v.ok) << v.collision.what;
  EXPECT_DOUBLE_EQ(v.t, 1.0);
  EXPECT_GT(v.states, 1);
  // The self-collision states at most self_step_m = 1 cm of displacement apart: at least
  // bound / 1 cm of them.
  EXPECT_GE(v.states, static_cast<int>(checker.displacement_bound(qa, qb, {}) / 0.01));
  EXPECT_GT(v.min_clearance_m, 0);
  EXPECT_DOUBLE_EQ(v.min_clearance_m, ArmCheckParams{}.clearance_cap_m);  // nothing within the cap
  EXPECT_TRUE(motion_valid(checker, {}, qa, qb));

  // A motion of zero length.
  const MotionVerdict still = verify_motion(checker, {}, qa, qa);
  EXPECT_TRUE(still.ok);
  EXPECT_GE(still.states, 1);
}

TEST_F(MotionCheck, EndInCollisionFails) {
  const CollisionWorld world(test::floor_and({test::thin_wall(1, 0.3, 0.7, 0.21, 0.51)}), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  const VectorXd blocked = test::stretched(0.0);
  EXPECT_FALSE(motion_valid(checker, {}, qa, blocked));
  EXPECT_FALSE(verify_motion(checker, {}, qa, blocked).ok);
  EXPECT_FALSE(verify_motion(checker, {}, blocked, qa).ok);
  const MotionVerdict at = verify_motion(checker, {}, blocked, qa);
  EXPECT_DOUBLE_EQ(at.t, 0.0);
  EXPECT_EQ(at.states, 1);
}

TEST_F(MotionCheck, InvalidEndFailsTheFastCheck) {
  // One end just beyond joint 1's upper limit, every other state of the motion within the
  // limits: the fast check tests the far end (the first is taken to be valid, as OMPL
  // takes it), the exact one both.
  const CollisionWorld world(test::floor_and({}), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  const VectorXd beyond = test::stretched(arm.upper()[0] + 1e-3), inside = test::stretched(2.0);
  ASSERT_FALSE(checker.valid(beyond, {}));
  ASSERT_TRUE(checker.valid(inside, {}));
  EXPECT_FALSE(motion_valid(checker, {}, inside, beyond));
  EXPECT_FALSE(verify_motion(checker, {}, beyond, inside).ok);
  EXPECT_FALSE(verify_motion(checker, {}, inside, beyond).ok);
}

TEST_F(MotionCheck, PathOverTheWall) {
  const CollisionWorld world(test::floor_and({test::thin_wall(1, 0.3, 0.7, 0.21, 0.51)}), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  // Over the wall: the arm raised 45° at joint 2 (its axis at x ≥ 0.3 is above z = 0.66).
  VectorXd up_a = qa, up_b = qb, over = test::stretched(0.0);
  up_a[1] = up_b[1] = over[1] = M_PI / 4;
  const std::vector<VectorXd> path{qa, up_a, over, up_b, qb};
  for (const VectorXd& q : path) ASSERT_TRUE(checker.valid(q, {}));
  const MotionVerdict v = verify_path(checker, {}, path);
  EXPECT_TRUE(v.ok) << v.collision.what << " at " << v.t;
  EXPECT_DOUBLE_EQ(v.t, 4.0);
  EXPECT_GT(v.min_clearance_m, 0.0);
  // Over and back straight through it: fails in segment 3.
  const MotionVerdict bad = verify_path(checker, {}, {qa, up_a, up_b, qb, qa});
  EXPECT_FALSE(bad.ok);
  EXPECT_GT(bad.t, 3.0);
  EXPECT_LT(bad.t, 4.0);
  // One waypoint: a path that stays put.
  EXPECT_TRUE(verify_path(checker, {}, {qa}).ok);
}

}  // namespace
}  // namespace wsm::plan
