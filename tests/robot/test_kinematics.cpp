// SPDX-License-Identifier: BSD-3-Clause
// Kinematics: FK against the model, IK round trips and success rates on poses reached by random
// in-limit configurations (so every target is reachable), determinism, and bad inputs.
#include <gmock/gmock.h>

#include <limits>
#include <numbers>

#include "robot_test_util.h"
#include "wsm/robot/kinematics.h"

namespace wsm::robot {
namespace {

using robot_test::pose_near;

// Solves IK for `count` poses of random in-limit configurations (seed 7) from the reference
// configuration; returns the success fraction and checks every solution by FK.
double success_rate(const RobotModel& model, int count) {
  Kinematics kin(model);
  std::mt19937_64 rng(7);
  const IkParams params;
  int ok = 0;
  for (int k = 0; k < count; ++k) {
    const Eigen::VectorXd q_truth = robot_test::random_q(model, rng);
    const core::Pose target = model.tcp_pose(q_truth);
    const IkResult r = kin.solve(target, model.reference_configuration(), params);
    if (r.status != IkStatus::ok) continue;
    ++ok;
    EXPECT_TRUE(model.within_limits(r.q)) << r.q.transpose();
    EXPECT_TRUE(pose_near(model.tcp_pose(r.q), target, params.position_tolerance_m,
                          params.rotation_tolerance_rad));
    EXPECT_NEAR(r.position_error_m, core::translation_error_m(model.tcp_pose(r.q), target), 1e-12);
  }
  return static_cast<double>(ok) / count;
}

TEST(Kinematics, FkMatchesTheModel) {
  const RobotModel m = RobotModel::builtin();
  const Kinematics kin(m);
  std::mt19937_64 rng(1);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = robot_test::random_q(m, rng);
    EXPECT_TRUE(pose_near(kin.tcp_pose(q), m.tcp_pose(q), 0, 0));
  }
}

TEST(Kinematics, RoundTripFromANearbySeed) {
  const RobotModel m = RobotModel::builtin();
  Kinematics kin(m);
  Eigen::VectorXd q(7);
  q << 0.3, 0.5, -0.2, -1.2, 0.4, 0.9, -0.6;
  const core::Pose target = m.tcp_pose(q);
  const Eigen::VectorXd seed = q + Eigen::VectorXd::Constant(7, 0.05);
  const IkResult r = kin.solve(target, seed);
  ASSERT_EQ(r.status, IkStatus::ok) << to_string(r.status);
  EXPECT_EQ(r.attempts, 1);  // the seed's start succeeds and ends the search
  EXPECT_TRUE(pose_near(m.tcp_pose(r.q), target, 1e-4, 1e-3));
  EXPECT_LT(r.position_error_m, 1e-4);
  EXPECT_LT(r.rotation_error_rad, 1e-3);
}

TEST(Kinematics, BuiltinSuccessRate) { EXPECT_GE(success_rate(RobotModel::builtin(), 200), 0.99); }

TEST(Kinematics, PandaSuccessRate) {
  WSM_REQUIRE_DATA(urdf, robot_test::kPandaUrdf);
  EXPECT_GE(success_rate(RobotModel::load_urdf(urdf), 200), 0.99);
}

TEST(Kinematics, IiwaSuccessRate) {
  WSM_REQUIRE_DATA(urdf, robot_test::kIiwaSpheresUrdf);
  EXPECT_GE(success_rate(RobotModel::load_urdf(urdf), 100), 0.99);
}

TEST(Kinematics, SameSeedSameResult) {
  const RobotModel m = RobotModel::builtin();
  Kinematics a(m), b(m);
  std::mt19937_64 rng(11);
  const core::Pose target = m.tcp_pose(robot_test::random_q(m, rng));
  IkParams p;
  p.seed = 5;
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(7);
  const IkResult first = a.solve(target, seed, p);
  (void)a.solve(m.tcp_pose(Eigen::VectorXd::Constant(7, 0.3)), seed, p);  // history does not matter
  const IkResult again = a.solve(target, seed, p), other = b.solve(target, seed, p);
  EXPECT_EQ(first.q, again.q);
  EXPECT_EQ(first.q, other.q);
  EXPECT_EQ(first.attempts, other.attempts);
}

TEST(Kinematics, UnreachablePose) {
  const RobotModel m = RobotModel::builtin();
  Kinematics kin(m);
  core::Pose far = core::Pose::Identity();
  far.translation() = Eigen::Vector3d(3, 0, 0.5);  // the arm reaches 1.3 m from the shoulder
  IkParams p;
  p.restarts = 5;
  const IkResult r = kin.solve(far, Eigen::VectorXd::Zero(7), p);
  EXPECT_EQ(r.status, IkStatus::unreachable);
  EXPECT_EQ(r.attempts, 6);
  EXPECT_EQ(r.solutions, 0);
  EXPECT_GT(r.position_error_m, 1.5);
  EXPECT_EQ(to_string(r.status), "unreachable");
}

TEST(Kinematics, ReachableOnlyOutsideTheLimits) {
  // A one-joint arm limited to [0, 1] rad whose 1 m link must turn to -1.5 rad.
  const std::string xml = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
    <joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/></joint></robot>)";
  RobotLoadParams lp;
  lp.tip_link = "c";
  const RobotModel m = RobotModel::parse_urdf(xml, {}, lp);
  Kinematics kin(m);
  Eigen::VectorXd q(1);
  q << -1.5;
  IkParams p;
  p.restarts = 3;
  const IkResult r = kin.solve(m.tcp_pose(q), Eigen::VectorXd::Zero(1), p);
  EXPECT_EQ(r.status, IkStatus::invalid) << to_string(r.status);
  EXPECT_LT(r.position_error_m, 1e-4);
  EXPECT_FALSE(m.within_limits(r.q));
}

TEST(Kinematics, WrapsRevoluteJointsIntoTheirLimits) {
  // A continuous joint (limits [-pi, pi]) with a 1 m link: from -3.0 the shortest way to the
  // target at 3.0 rad goes down past -pi, to 3.0 - 2 pi, which must come back by a whole turn.
  const std::string xml = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
    <joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/></joint></robot>)";
  RobotLoadParams lp;
  lp.tip_link = "c";
  const RobotModel m = RobotModel::parse_urdf(xml, {}, lp);
  Kinematics kin(m);
  const core::Pose target = m.tcp_pose(Eigen::VectorXd::Constant(1, 3.0));
  const IkResult r = kin.solve(target, Eigen::VectorXd::Constant(1, -3.0));
  ASSERT_EQ(r.status, IkStatus::ok);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_NEAR(r.q[0], 3.0, 1e-4);
}

TEST(Kinematics, BadInputs) {
  const RobotModel m = RobotModel::builtin();
  Kinematics kin(m);
  const core::Pose target = m.tcp_pose(Eigen::VectorXd::Zero(7));
  EXPECT_THROW_WITH(kin.solve(target, Eigen::VectorXd::Zero(6)), std::invalid_argument,
                    "[wsm::robot::Kinematics::solve] q_seed must have 7 finite entries (has 6)");
  Eigen::VectorXd nan_seed = Eigen::VectorXd::Zero(7);
  nan_seed[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_WITH(kin.solve(target, nan_seed), std::invalid_argument,
                    "q_seed must have 7 finite entries");
  core::Pose bad = target;
  bad.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW_WITH(kin.solve(bad, Eigen::VectorXd::Zero(7)), std::invalid_argument,
                    "not a finite rigid transform");
  IkParams p;
  p.position_tolerance_m = 0;
  EXPECT_THROW_WITH(kin.solve(target, Eigen::VectorXd::Zero(7), p), std::invalid_argument,
                    "position_tolerance_m=0");
  p = {};
  p.restarts = -1;
  EXPECT_THROW_WITH(kin.solve(target, Eigen::VectorXd::Zero(7), p), std::invalid_argument,
                    "restarts=-1");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[6] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_WITH(kin.tcp_pose(q), std::invalid_argument, "q[6]=nan");
}

}  // namespace
}  // namespace wsm::robot
