// SPDX-License-Identifier: BSD-3-Clause
// The joint-space planner with the built-in arm: around a wall that blocks the straight
// sweep, every returned path re-checked densely (0.002 rad steps) by the state check alone;
// the straight motion when free; determinism per seed; the start and goal checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "plan/plan_scenes.h"
#include "support/test_support.h"
#include "wsm/plan/joint_planner.h"

namespace wsm::plan {
namespace {

using Eigen::VectorXd;

const octree::LocalitySphere kSphere{};

// Every segment of `path` interpolated at steps of at most `step_rad` on every joint, each
// state checked by ArmChecker::valid. Returns the number of invalid states; `first` the first.
int dense_invalid(const ArmChecker& checker, const std::vector<VectorXd>& path, double step_rad, std::string& first) {
  int bad = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const VectorXd& a = path[i];
    const VectorXd& b = path[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / step_rad)));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      StateCollision why;
      if (!checker.valid(a + t * (b - a), {}, &why)) {
        if (bad++ == 0) first = "segment " + std::to_string(i) + " t=" + std::to_string(t) + ": " + why.what;
      }
    }
  }
  return bad;
}

class JointPlanner : public ::testing::Test {
 protected:
  const robot::RobotModel arm = robot::RobotModel::builtin();
  const VectorXd start = test::stretched(-0.6), goal = test::stretched(0.6);
  // 4 mm wall across the sweep, x in [0.3, 0.7], z in [0.21, 0.51] (the shoulder at 0.36).
  const CollisionWorld walled{test::floor_and({test::thin_wall(1, 0.3, 0.7, 0.21, 0.51)}), -1, kSphere};
  const CollisionWorld open{test::floor_and({}), -1, kSphere};

  void expect_sound(const ArmChecker& checker, const JointPath& p) const {
    ASSERT_EQ(p.status, JointPlanStatus::ok) << p.detail;
    ASSERT_GE(p.waypoints.size(), 2u);
    EXPECT_EQ(p.waypoints.front(), start);
    EXPECT_EQ(p.waypoints.back(), goal);
    for (const VectorXd& q : p.waypoints) {
      EXPECT_EQ(q.size(), 7);
      EXPECT_TRUE(arm.within_limits(q));
    }
    std::string first;
    EXPECT_EQ(dense_invalid(checker, p.waypoints, 0.002, first), 0) << first;
  }
};

TEST_F(JointPlanner, AroundTheWall) {
  const ArmChecker checker(arm, walled, core::Pose::Identity());
  ASSERT_TRUE(checker.valid(start, {}));
  ASSERT_TRUE(checker.valid(goal, {}));
  ASSERT_FALSE(motion_valid(checker, {}, start, goal));  // the straight sweep is blocked
  const JointPath p = plan_joint_path(checker, {}, start, goal);
  expect_sound(checker, p);
  EXPECT_GE(p.planner_calls, 1);
  EXPECT_GT(p.waypoints.size(), 2u);
  EXPECT_TRUE(verify_path(checker, {}, p.waypoints).ok);
  EXPECT_EQ(p.detail, "");
}

TEST_F(JointPlanner, SameSeedSamePath) {
  const ArmChecker checker(arm, walled, core::Pose::Identity());
  JointPlanParams params;
  params.seed = 42;
  const JointPath a = plan_joint_path(checker, {}, start, goal, params);
  const JointPath b = plan_joint_path(checker, {}, start, goal, params);
  ASSERT_EQ(a.status, JointPlanStatus::ok) << a.detail;
  ASSERT_EQ(b.status, JointPlanStatus::ok) << b.detail;
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]) << "waypoint " << i;
  EXPECT_EQ(a.planner_calls, b.planner_calls);
}

TEST_F(JointPlanner, StraightMotionWhenFree) {
  const ArmChecker checker(arm, open, core::Pose::Identity());
  const JointPath p = plan_joint_path(checker, {}, start, goal);
  expect_sound(checker, p);
  EXPECT_EQ(p.planner_calls, 0);
  EXPECT_EQ(p.waypoints.size(), 2u);
  // From a configuration to itself.
  const JointPath still = plan_joint_path(checker, {}, start, start);
  ASSERT_EQ(still.status, JointPlanStatus::ok) << still.detail;
  EXPECT_EQ(still.planner_calls, 0);
}

TEST_F(JointPlanner, OtherPlanners) {
  // PRM by name. (OMPL's unidirectional RRT is left out: its goal-bias draws come from OMPL's
  // process-wide generator, not from the seeded sampler, so whether it finds this path within
  // a time limit is not reproducible — under the sanitizers it missed three 60 s calls.)
  const ArmChecker checker(arm, walled, core::Pose::Identity());
  JointPlanParams params;
  params.planner = "prm";
  // A time limit far beyond need (PRM stops at its first path, 0.5 s here in a Release build):
  // the result must not depend on the machine's speed or a sanitizer's.
  params.max_time_s = 60;
  SCOPED_TRACE("prm");
  expect_sound(checker, plan_joint_path(checker, {}, start, goal, params));
}

TEST_F(JointPlanner, StartOrGoalInCollision) {
  const ArmChecker checker(arm, walled, core::Pose::Identity());
  const VectorXd blocked = test::stretched(0.0);  // the arm through the wall
  ASSERT_FALSE(checker.valid(blocked, {}));
  const JointPath s = plan_joint_path(checker, {}, blocked, goal);
  EXPECT_EQ(s.status, JointPlanStatus::start_invalid);
  EXPECT_NE(s.detail.find("start"), std::string::npos) << s.detail;
  EXPECT_NE(s.detail.find("object 1 (wall)"), std::string::npos) << s.detail;
  EXPECT_TRUE(s.waypoints.empty());
  const JointPath g = plan_joint_path(checker, {}, start, blocked);
  EXPECT_EQ(g.status, JointPlanStatus::goal_invalid);
  EXPECT_NE(g.detail.find("goal"), std::string::npos) << g.detail;
  EXPECT_TRUE(g.waypoints.empty());
  // Outside the limits.
  VectorXd beyond = goal;
  beyond[3] = arm.upper()[3] + 0.05;
  EXPECT_EQ(plan_joint_path(checker, {}, start, beyond).status, JointPlanStatus::goal_invalid);
  EXPECT_EQ(plan_joint_path(checker, {}, beyond, goal).status, JointPlanStatus::start_invalid);
  EXPECT_EQ(to_string(JointPlanStatus::goal_invalid), "goal_invalid");
}

TEST_F(JointPlanner, BadInputsThrow) {
  const ArmChecker checker(arm, open, core::Pose::Identity());
  JointPlanParams p;
  p.planner = "astar";
  EXPECT_THROW_WITH(plan_joint_path(checker, {}, start, goal, p), std::invalid_argument, "'astar'");
  EXPECT_THROW_WITH(plan_joint_path(checker, {}, start, goal, p), std::invalid_argument, "rrtconnect");
  for (const std::string& name : joint_planner_names()) {
    EXPECT_THROW_WITH(plan_joint_path(checker, {}, start, goal, p), std::invalid_argument, name);
  }
  EXPECT_EQ(joint_planner_names().size(), 11u);
  p = {};
  p.max_time_s = 0;
  EXPECT_THROW_WITH(plan_joint_path(checker, {}, start, goal, p), std::invalid_argument, "max_time_s");
  p = {};
  p.max_calls = 0;
  EXPECT_THROW_WITH(plan_joint_path(checker, {}, start, goal, p), std::invalid_argument, "max_calls");
  p = {};
  p.motion.step_m = -1;
  EXPECT_THROW_WITH(plan_joint_path(checker, {}, start, goal, p), std::invalid_argument, "step_m");
  EXPECT_THROW_WITH(plan_joint_path(checker, {}, VectorXd::Zero(6), goal), std::invalid_argument, "7");
  VectorXd nan = goal;
  nan[2] = std::nan("");
  EXPECT_THROW(plan_joint_path(checker, {}, start, nan), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::plan
