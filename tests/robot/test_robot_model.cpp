// SPDX-License-Identifier: BSD-3-Clause
// RobotModel: the built-in arm, the Panda and the iiwa 14 of ../shared/data against their URDFs,
// mesh collision shapes, and the errors of bad files and bad parameters.
#include <gmock/gmock.h>

#include <limits>
#include <numbers>

#include "robot_test_util.h"
#include "wsm/io/file_error.h"
#include "wsm/robot/builtin_arm.h"

namespace wsm::robot {
namespace {

using robot_test::pose_near;

constexpr double kDeg = std::numbers::pi / 180;

TEST(RobotModel, BuiltinArmChainAndLimits) {
  const RobotModel m = RobotModel::builtin();
  EXPECT_EQ(m.name(), "wsm_arm");
  ASSERT_EQ(m.dof(), 7);
  EXPECT_EQ(m.joint_names().front(), "wsm_joint_1");
  EXPECT_EQ(m.joint_names().back(), "wsm_joint_7");
  const double limits_deg[7] = {170, 120, 170, 120, 170, 120, 175};
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(m.upper()[i], limits_deg[i] * kDeg, 1e-9) << i;
    EXPECT_NEAR(m.lower()[i], -limits_deg[i] * kDeg, 1e-9) << i;
  }
  // 8 arm links, the hand and two fingers; the base first, the fingers last.
  ASSERT_EQ(m.links().size(), 11u);
  EXPECT_EQ(m.links()[0].name, "wsm_link_0");
  EXPECT_EQ(m.links()[0].parent, -1);
  EXPECT_EQ(m.links()[m.tip_link()].name, "wsm_hand");
  EXPECT_TRUE(m.links()[m.tip_link()].gripper);
  EXPECT_FALSE(m.links()[7].gripper);
  for (std::size_t i = 1; i < m.links().size(); ++i)
    EXPECT_LT(m.links()[i].parent, static_cast<int>(i));
  EXPECT_EQ(m.reference_configuration(), Eigen::VectorXd::Zero(7));
}

TEST(RobotModel, BuiltinTcpStraightUpAtZero) {
  const RobotModel m = RobotModel::builtin();
  // 0.36 + 0.42 + 0.40 + 0.126 to the flange, then the hand: wrist 0.10 + palm 0.04 + fingers
  // 0.05 = 0.19 m; every frame parallel to the base.
  core::Pose expected = core::Pose::Identity();
  expected.translation() = Eigen::Vector3d(0, 0, 0.36 + 0.42 + 0.40 + 0.126 + 0.19);
  EXPECT_TRUE(pose_near(m.tcp_pose(Eigen::VectorXd::Zero(7)), expected, 1e-12, 1e-12));
  EXPECT_TRUE(pose_near(m.T_tip_tcp(), core::Pose(Eigen::Translation3d(0, 0, 0.19)), 1e-12, 1e-12));
  // The flange link's frame sits 0.126 m above joint 6.
  std::vector<core::Pose> poses;
  m.link_poses(Eigen::VectorXd::Zero(7), poses);
  EXPECT_NEAR(poses[m.link_index("wsm_link_6")].translation().z(), 1.18, 1e-12);
  EXPECT_NEAR(poses[m.tip_link()].translation().z(), 1.306, 1e-12);
}

TEST(RobotModel, LinkPosesAgreeWithTcpPose) {
  const RobotModel m = RobotModel::builtin();
  std::mt19937_64 rng(3);
  std::vector<core::Pose> poses;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = robot_test::random_q(m, rng);
    m.link_poses(q, poses);
    EXPECT_TRUE(pose_near(poses[m.tip_link()] * m.T_tip_tcp(), m.tcp_pose(q), 1e-12, 1e-12));
  }
  // Joint 2 turns about +y: at 90° the arm above the shoulder (0.36 m) lies along +x.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[1] = 0.5 * std::numbers::pi;
  EXPECT_NEAR(m.tcp_pose(q).translation().x(), 0.42 + 0.40 + 0.126 + 0.19, 1e-12);
  EXPECT_NEAR(m.tcp_pose(q).translation().z(), 0.36, 1e-12);
}

TEST(RobotModel, BuiltinGripperMatchesTheAccessGripper) {
  const RobotModel m = RobotModel::builtin();
  const GripperInfo& g = m.gripper();
  ASSERT_TRUE(g.present);
  EXPECT_NEAR(g.max_opening_m, 0.085, 1e-12);
  EXPECT_NEAR(g.opening_m, 0.085, 1e-12);
  EXPECT_NEAR(g.finger_length_m, 0.05, 1e-12);
  EXPECT_EQ(g.finger_links.size(), 2u);
  // wsm::access::parallel_jaw_mesh(GripperParams{}, 0.085) spans x ±0.035 (the wrist), y ±0.0525
  // (the palm: 0.085 + 2 × 0.01), z from -(0.05 + 0.04 + 0.10) to 0 in the TCP frame.
  const core::Bounds3 b = m.gripper_mesh_tcp().bounds();
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(b.min.x(), -0.035, 1e-6);
  EXPECT_NEAR(b.max.x(), 0.035, 1e-6);
  EXPECT_NEAR(b.max.y(), 0.0525, 1e-6);
  EXPECT_NEAR(b.min.z(), -0.19, 1e-6);
  EXPECT_NEAR(b.max.z(), 0.0, 1e-6);
  EXPECT_EQ(m.gripper_mesh_tcp().triangles.size(), 4u * 12u);
  // Half open: the fingers' inner faces 25 mm from the TCP, and the TCP stays at the tips.
  RobotLoadParams p;
  p.finger_opening_m = 0.05;
  const RobotModel half = RobotModel::builtin(p);
  EXPECT_NEAR(half.gripper().opening_m, 0.05, 1e-12);
  for (const Eigen::Vector3f& v : half.gripper_mesh_tcp().vertices) {
    if (v.z() > -0.05f + 1e-6f) {
      EXPECT_GE(std::abs(v.y()), 0.025f - 1e-6f);
      EXPECT_LE(std::abs(v.y()), 0.035f + 1e-6f);
    }
  }
}

TEST(RobotModel, WithinLimits) {
  const RobotModel m = RobotModel::builtin();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  EXPECT_TRUE(m.within_limits(q));
  q[3] = 121 * kDeg;
  EXPECT_FALSE(m.within_limits(q));
  EXPECT_TRUE(m.within_limits(q, 2 * kDeg));
  q[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(m.within_limits(q));
  EXPECT_FALSE(m.within_limits(Eigen::VectorXd::Zero(6)));
}

TEST(RobotModel, BadConfigurations) {
  const RobotModel m = RobotModel::builtin();
  std::vector<core::Pose> poses;
  EXPECT_THROW_WITH(
      m.link_poses(Eigen::VectorXd::Zero(6), poses), std::invalid_argument,
      "[wsm::robot::RobotModel::link_poses] q has 6 entries, robot 'wsm_arm' has 7 joints");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_WITH(m.tcp_pose(q), std::invalid_argument, "q[2]=nan (wsm_joint_3) is not finite");
  EXPECT_THROW_WITH(m.link_poses(q, poses), std::invalid_argument, "is not finite");
}

TEST(RobotModel, CopiesShareTheirData) {
  const RobotModel a = RobotModel::builtin();
  const RobotModel b =
      a;  // NOLINT(performance-unnecessary-copy-initialization): the copy is the test
  EXPECT_EQ(&a.links(), &b.links());
}

TEST(RobotModel, PandaFromItsUrdf) {
  WSM_REQUIRE_DATA(urdf, robot_test::kPandaUrdf);
  const RobotModel m = RobotModel::load_urdf(urdf);
  EXPECT_EQ(m.name(), "panda");
  ASSERT_EQ(m.dof(), 7);
  EXPECT_EQ(m.joint_names()[3], "panda_joint4");
  EXPECT_DOUBLE_EQ(m.lower()[3], -3.0718);
  EXPECT_DOUBLE_EQ(m.upper()[3], -0.0698);
  EXPECT_DOUBLE_EQ(m.lower()[5], -0.0175);
  EXPECT_DOUBLE_EQ(m.upper()[5], 3.7525);
  // The fingers hang from panda_hand, which is the tip; link0..link8, the hand, two fingers.
  EXPECT_EQ(m.links()[m.tip_link()].name, "panda_hand");
  EXPECT_EQ(m.links().size(), 12u);
  ASSERT_TRUE(m.gripper().present);
  EXPECT_NEAR(m.gripper().max_opening_m, 0.08, 1e-12);
  // TCP: finger joint origin z 0.0584 + finger sphere centre z 0.045 + radius 0.012 = 0.1154 m;
  // the closing axis is panda_finger_joint1's +y of panda_hand, so no rotation.
  EXPECT_TRUE(
      pose_near(m.T_tip_tcp(), core::Pose(Eigen::Translation3d(0, 0, 0.1154)), 1e-12, 1e-12));
  // Finger spheres span z 0.03 - 0.012 to 0.045 + 0.012 of the finger frame.
  EXPECT_NEAR(m.gripper().finger_length_m, 0.039, 1e-12);
  // The reference configuration is the centre of the limits (q = 0 is outside joint 4's, and
  // with joint 6 at 0 the hand would hang beside link 5).
  EXPECT_DOUBLE_EQ(m.reference_configuration()[3], 0.5 * (-3.0718 - 0.0698));
  EXPECT_DOUBLE_EQ(m.reference_configuration()[5], 0.5 * (-0.0175 + 3.7525));
  EXPECT_FALSE(m.within_limits(Eigen::VectorXd::Zero(7)));
}

TEST(RobotModel, PandaFlangeAtZero) {
  WSM_REQUIRE_DATA(urdf, robot_test::kPandaUrdf);
  const RobotModel m = RobotModel::load_urdf(urdf);
  std::vector<core::Pose> poses;
  m.link_poses(Eigen::VectorXd::Zero(7), poses);
  // From the URDF's joint origins at q = 0 (its 1.57079632679 is π/2 to 1e-11): joint1 lifts 0.333;
  // joint2 turns by Rx(-90°), so joint3's (0, -0.316, 0) is +0.316 up (0.649); joint4 shifts x by
  // 0.0825; link4's frame is Rx(90°), so joint5's (-0.0825, 0.384, 0) is x -0.0825 and up 0.384
  // (1.033); joint7 shifts x by 0.088; link7's frame is Rx(180°) (z down), so joint8's 0.107 along
  // z is down: the flange (panda_link8) is at (0.088, 0, 0.926) and points down.
  const core::Pose& flange = poses[m.link_index("panda_link8")];
  EXPECT_TRUE(flange.translation().isApprox(Eigen::Vector3d(0.088, 0, 0.926), 1e-9))
      << flange.translation().transpose();
  EXPECT_TRUE(flange.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-9));
  // The TCP 0.1154 m further down.
  EXPECT_TRUE(m.tcp_pose(Eigen::VectorXd::Zero(7))
                  .translation()
                  .isApprox(Eigen::Vector3d(0.088, 0, 0.926 - 0.1154), 1e-9));
}

TEST(RobotModel, PandaFingerOpening) {
  WSM_REQUIRE_DATA(urdf, robot_test::kPandaUrdf);
  RobotLoadParams p;
  p.finger_opening_m = 0.02;  // each finger 0.01 along ±y of the hand
  const RobotModel m = RobotModel::load_urdf(urdf, p);
  std::vector<core::Pose> poses;
  m.link_poses(m.reference_configuration(), poses);
  const core::Pose T_hand_left =
      poses[m.tip_link()].inverse() * poses[m.link_index("panda_leftfinger")];
  const core::Pose T_hand_right =
      poses[m.tip_link()].inverse() * poses[m.link_index("panda_rightfinger")];
  EXPECT_TRUE(T_hand_left.translation().isApprox(Eigen::Vector3d(0, 0.01, 0.0584), 1e-12));
  EXPECT_TRUE(T_hand_right.translation().isApprox(Eigen::Vector3d(0, -0.01, 0.0584), 1e-12));
  p.finger_opening_m = 0.081;
  EXPECT_THROW_WITH(RobotModel::load_urdf(urdf, p), std::invalid_argument,
                    "finger_opening_m=0.081 must be <= the fingers' stroke 0.08");
}

TEST(RobotModel, PandaCutAtAChosenTip) {
  WSM_REQUIRE_DATA(urdf, robot_test::kPandaUrdf);
  RobotLoadParams p;
  p.tip_link = "panda_link4";
  const RobotModel m = RobotModel::load_urdf(urdf, p);
  EXPECT_EQ(m.dof(), 4);
  EXPECT_FALSE(m.gripper().present);
  EXPECT_TRUE(m.T_tip_tcp().isApprox(core::Pose::Identity()));
  EXPECT_TRUE(m.gripper_mesh_tcp().empty());
  EXPECT_EQ(m.link_index("panda_link5"), -1);  // behind a movable joint off the chain
  p.base_link = "panda_link2";
  p.tip_link = "panda_link7";
  const RobotModel upper = RobotModel::load_urdf(urdf, p);
  EXPECT_EQ(upper.dof(), 5);
  EXPECT_EQ(upper.joint_names().front(), "panda_joint3");
  EXPECT_EQ(upper.links().front().name, "panda_link2");
}

TEST(RobotModel, IiwaFromItsUrdf) {
  WSM_REQUIRE_DATA(urdf, robot_test::kIiwaSpheresUrdf);
  const RobotModel m = RobotModel::load_urdf(urdf);
  EXPECT_EQ(m.name(), "iiwa14");
  ASSERT_EQ(m.dof(), 7);
  EXPECT_FALSE(m.gripper().present);
  // No fingers: the tip is the child of the last movable joint; the flange frames rigidly
  // attached to it are kept.
  EXPECT_EQ(m.links()[m.tip_link()].name, "iiwa_link_7");
  EXPECT_NE(m.link_index("iiwa_link_ee"), -1);
  EXPECT_NEAR(m.upper()[6], 175 * kDeg, 1e-9);
  // Straight up at q = 0: 0.1575 + 0.2025 + 0.2045 + 0.2155 + 0.1845 + 0.2155 + 0.081 = 1.261.
  EXPECT_TRUE(m.tcp_pose(Eigen::VectorXd::Zero(7))
                  .translation()
                  .isApprox(Eigen::Vector3d(0, 0, 1.261), 1e-12));
}

TEST(RobotModel, IiwaPrimitiveUrdfNeedsItsMissingMeshes) {
  // This flavour's link_6 and link_7 are collision meshes that ../shared/data does not ship.
  WSM_REQUIRE_DATA(urdf, robot_test::kIiwaPrimitiveUrdf);
  EXPECT_THROW_WITH(
      RobotModel::load_urdf(urdf), io::FileError,
      "link 'iiwa_link_6': collision mesh "
      "'package://drake_models/iiwa_description/meshes/iiwa14/collision/link_6.obj' not found");
}

// Two Panda links with franka_ros's collision meshes, by absolute path and by package://.
TEST(RobotModel, MeshCollisionShapes) {
  WSM_REQUIRE_DATA(meshes, "robot_franka_panda/franka_ros/meshes/collision");
  const std::string xml = R"(<robot name="two_links">
    <link name="link0"><collision><geometry><mesh filename=")" +
                          (meshes / "link0.stl").string() + R"("/></geometry></collision></link>
    <link name="link1"><collision><geometry><mesh filename="package://franka_ros/meshes/collision/link1.stl" scale="1 1 2"/></geometry></collision></link>
    <joint name="joint1" type="revolute"><parent link="link0"/><child link="link1"/><origin xyz="0 0 0.333"/>
      <axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="87" velocity="2.1"/></joint>
  </robot>)";
  // package:// is looked up beside and above the mesh root: robot_franka_panda/franka_ros.
  const RobotModel m =
      RobotModel::parse_urdf(xml, wsm::test::data_dir() / "robot_franka_panda/drake_models/urdf");
  ASSERT_EQ(m.links().size(), 2u);
  ASSERT_EQ(m.links()[0].shapes.size(), 1u);
  const CollisionShape& base = m.links()[0].shapes[0];
  ASSERT_EQ(base.kind, ShapeKind::mesh);
  ASSERT_TRUE(base.mesh);
  EXPECT_GT(base.mesh->triangles.size(), 100u);
  // link0.stl: the Panda's base, about 0.14 m tall and in metres.
  const core::Bounds3 b = base.mesh->bounds();
  EXPECT_NEAR(b.min.z(), 0.0, 0.01);
  EXPECT_GT(b.max.z(), 0.1);
  EXPECT_LT(b.max.z(), 0.2);
  EXPECT_TRUE(base.mesh->uvs.empty() && base.mesh->normals.empty());
  // The scale applies along z only: link1.stl spans about z -0.19..0 unscaled.
  const core::Bounds3 b1 = m.links()[1].shapes[0].mesh->bounds();
  EXPECT_LT(b1.min.z(), -0.3);
  EXPECT_FALSE(m.gripper().present);
  EXPECT_EQ(m.links()[m.tip_link()].name, "link1");
}

// --- bad files --------------------------------------------------------------------------------

std::string one_joint_urdf(const std::string& joint_type, const std::string& extra_link = "") {
  return R"(<robot name="r"><link name="a"/><link name="b"/>)" + extra_link +
         R"(<joint name="j" type=")" + joint_type +
         R"("><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
         <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
}

TEST(RobotModel, MalformedXml) {
  EXPECT_THROW_WITH(RobotModel::parse_urdf("<robot name=\"r\"><link name=\"a\"></robot>", {}),
                    io::FileError, "<urdf text>: malformed XML at line 1");
  EXPECT_THROW_WITH(RobotModel::parse_urdf("", {}), io::FileError, "malformed XML");
  EXPECT_THROW_WITH(RobotModel::parse_urdf("<sdf/>", {}), io::FileError,
                    "the root element is not <robot>");
  EXPECT_THROW_WITH(RobotModel::load_urdf("does-not-exist.urdf"), io::FileError,
                    "does-not-exist.urdf: cannot open");
}

TEST(RobotModel, BrokenTrees) {
  const std::string dangling = R"(<robot name="r"><link name="a"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="nope"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(dangling, {}), io::FileError,
                    "joint 'j' names child link 'nope', which is not defined");
  EXPECT_THROW_WITH(RobotModel::parse_urdf(one_joint_urdf("revolute", "<link name=\"c\"/>"), {}),
                    io::FileError, "the links do not form one tree");
  EXPECT_THROW_WITH(RobotModel::parse_urdf(one_joint_urdf("screw"), {}), io::FileError,
                    "joint 'j' has unknown type 'screw'");
  const std::string no_limit = R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>)";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(no_limit, {}), io::FileError,
                    "needs <limit> with effort and velocity");
}

// Caught before urdfdom, which would log them to the console.
TEST(RobotModel, BadValues) {
  const std::string bad_origin = R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0 zero 1"/></joint></robot>)";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(bad_origin, {}), io::FileError,
                    "<urdf text>: joint 'j': <origin xyz=\"0 zero 1\"> at line 2 needs 3 numbers");
  const std::string no_radius = R"(<robot name="r"><link name="a"/><link name="b">
      <collision><geometry><cylinder length="0.1"/></geometry></collision></link>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>)";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(no_radius, {}), io::FileError,
                    "link 'b': <cylinder> at line 2 has no radius");
  const std::string empty_geometry =
      R"(<robot name="r"><link name="a"><visual><geometry/></visual></link>
      <link name="b"/><joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>)";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(empty_geometry, {}), io::FileError,
                    "link 'a': <geometry> at line 1 holds no box, sphere, cylinder or mesh");
}

TEST(RobotModel, NoMovableJoint) {
  EXPECT_THROW_WITH(RobotModel::parse_urdf(one_joint_urdf("fixed"), {}), io::FileError,
                    "<urdf text>: no movable joint below the base link 'a'");
  RobotLoadParams p;
  p.tip_link = "b";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(one_joint_urdf("fixed"), {}, p), io::FileError,
                    "no movable joint between the base link 'a' and the tip link 'b'");
  EXPECT_THROW_WITH(RobotModel::parse_urdf(one_joint_urdf("floating"), {}), io::FileError,
                    "joint 'j' on the arm chain is floating or planar");
}

TEST(RobotModel, UnknownOrUnreachableLinks) {
  RobotLoadParams p;
  p.tip_link = "panda_hand";
  EXPECT_THROW_WITH(
      RobotModel::builtin(p), std::invalid_argument,
      "[wsm::robot::RobotModel] tip_link='panda_hand' is not a link of robot 'wsm_arm'");
  p = {};
  p.base_link = "nowhere";
  EXPECT_THROW_WITH(RobotModel::builtin(p), std::invalid_argument,
                    "base_link='nowhere' is not a link");
  p.base_link = "wsm_link_4";
  p.tip_link = "wsm_link_2";
  EXPECT_THROW_WITH(RobotModel::builtin(p), std::invalid_argument,
                    "tip_link 'wsm_link_2' is not below base_link 'wsm_link_4'");
}

TEST(RobotModel, AmbiguousTip) {
  // Two revolute branches below the base: two chain ends, so the tip must be named.
  const std::string two_arms =
      R"(<robot name="twins"><link name="base"/><link name="left"/><link name="right"/>
      <joint name="jl" type="continuous"><parent link="base"/><child link="left"/></joint>
      <joint name="jr" type="continuous"><parent link="base"/><child link="right"/></joint></robot>)";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(two_arms, {}), std::invalid_argument,
                    "robot 'twins' has several chain ends ('left', 'right'): set "
                    "RobotLoadParams::tip_link");
  RobotLoadParams p;
  p.tip_link = "right";
  const RobotModel right = RobotModel::parse_urdf(two_arms, {}, p);
  EXPECT_EQ(right.dof(), 1);
  EXPECT_EQ(right.joint_names().front(), "jr");
  EXPECT_EQ(right.link_index("left"), -1);
}

TEST(RobotModel, GivenTcp) {
  RobotLoadParams p;
  p.T_tip_tcp = core::Pose(Eigen::Translation3d(0, 0, 0.1));
  const RobotModel m = RobotModel::builtin(p);
  EXPECT_NEAR(m.tcp_pose(Eigen::VectorXd::Zero(7)).translation().z(), 1.306 + 0.1, 1e-12);
  EXPECT_TRUE(m.gripper().present);  // the fingers are still found
  core::Pose skew = core::Pose::Identity();
  skew.linear()(0, 1) = 0.5;
  p.T_tip_tcp = skew;
  EXPECT_THROW_WITH(RobotModel::builtin(p), std::invalid_argument,
                    "T_tip_tcp is not a finite rigid transform");
}

TEST(RobotModel, MissingMesh) {
  const std::string xml = R"(<robot name="r"><link name="a"/>
      <link name="b"><collision><geometry><mesh filename="package://pkg/meshes/does_not_exist.stl"/></geometry></collision></link>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>)";
  const wsm::test::ScratchDir dir;
  EXPECT_THROW_WITH(
      RobotModel::parse_urdf(xml, dir.path()), io::FileError,
      "link 'b': collision mesh 'package://pkg/meshes/does_not_exist.stl' not found (looked for " +
          (dir.path() / "pkg/meshes/does_not_exist.stl").string());
}

TEST(RobotModel, ContinuousJointLimits) {
  const RobotModel m = RobotModel::parse_urdf(one_joint_urdf("continuous"), {});
  ASSERT_EQ(m.dof(), 1);
  EXPECT_DOUBLE_EQ(m.lower()[0], -std::numbers::pi);
  EXPECT_DOUBLE_EQ(m.upper()[0], std::numbers::pi);
  EXPECT_EQ(m.joint_types()[0], JointType::continuous);
}

TEST(RobotModel, BadShapeSize) {
  const std::string xml = R"(<robot name="r"><link name="a"/>
      <link name="b"><collision><geometry><box size="0.1 0 0.1"/></geometry></collision></link>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>)";
  EXPECT_THROW_WITH(RobotModel::parse_urdf(xml, {}), io::FileError,
                    "link 'b': collision shape size 0 must be finite and > 0");
}

TEST(BuiltinArm, UrdfTextIsAvailable) {
  EXPECT_THAT(std::string(builtin_urdf()), testing::HasSubstr("<robot name=\"wsm_arm\">"));
  // The text parses to the same model as builtin().
  const RobotModel a = RobotModel::parse_urdf(builtin_urdf(), {}), b = RobotModel::builtin();
  EXPECT_EQ(a.links().size(), b.links().size());
  EXPECT_TRUE(pose_near(a.tcp_pose(Eigen::VectorXd::Zero(7)), b.tcp_pose(Eigen::VectorXd::Zero(7)),
                        1e-12, 1e-7));
}

}  // namespace
}  // namespace wsm::robot
