// SPDX-License-Identifier: BSD-3-Clause
// FCL geometry of the collision shapes against analytic cases, and self-collision of the
// built-in arm, the Panda and the iiwa 14: free at known free configurations, colliding when
// the arm is folded onto its base (checked by geometry), and the pair rule.
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <numbers>

#include "robot_test_util.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/robot/fcl_geometry.h"
#include "wsm/robot/self_collision.h"

namespace wsm::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

CollisionShape sphere(double r, const Eigen::Vector3d& at) {
  CollisionShape s;
  s.kind = ShapeKind::sphere;
  s.size = {r, 0, 0};
  s.T_link_shape.translation() = at;
  return s;
}

ShapeGeometry geometry(const CollisionShape& s) {
  RobotLink link;
  link.shapes = {s};
  return make_link_geometry(link).shapes.front();
}

TEST(FclGeometry, BoxAgainstSpheresInsideAndOutside) {
  CollisionShape box;
  box.kind = ShapeKind::box;
  box.size = {0.2, 0.1, 0.4};  // half sides 0.1, 0.05, 0.2
  const std::shared_ptr<fcl::CollisionGeometryd> g = make_fcl_geometry(box);
  ASSERT_EQ(g->getNodeType(), fcl::GEOM_BOX);
  EXPECT_EQ(static_cast<const fcl::Boxd&>(*g).side, Eigen::Vector3d(0.2, 0.1, 0.4));
  const fcl::Sphered ball(0.01);
  auto collide_at = [&](const Eigen::Vector3d& p) {
    fcl::CollisionResultd result;
    fcl::collide(g.get(), fcl::Transform3d::Identity(), &ball,
                 fcl::Transform3d(Eigen::Translation3d(p)), fcl::CollisionRequestd(), result);
    return result.isCollision();
  };
  EXPECT_TRUE(collide_at({0, 0, 0}));            // at the centre
  EXPECT_TRUE(collide_at({0.095, 0.04, 0.19}));  // inside, near a corner
  EXPECT_TRUE(collide_at({0.105, 0, 0}));        // 5 mm outside the face, radius 10 mm
  EXPECT_FALSE(collide_at({0.115, 0, 0}));       // 5 mm clear of the face
  EXPECT_FALSE(collide_at({0, 0.2, 0}));
  // Through shapes_collide, with the box turned 90° about z on a link placed at x = 1: its
  // 0.2 m side now lies along y.
  const ShapeGeometry b = geometry(box), s = geometry(sphere(0.01, Eigen::Vector3d::Zero()));
  core::Pose T_link = core::Pose::Identity();
  T_link.translation().x() = 1;
  T_link.linear() =
      Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto at = [](double x, double y) { return core::Pose(Eigen::Translation3d(x, y, 0)); };
  EXPECT_TRUE(shapes_collide(b, T_link, s, at(1, 0.09)));
  EXPECT_FALSE(shapes_collide(b, T_link, s, at(1.09, 0)));
  EXPECT_TRUE(shapes_collide(b, T_link, s, at(1.055, 0)));
}

TEST(FclGeometry, EveryKind) {
  const auto s = make_fcl_geometry(sphere(0.3, Eigen::Vector3d::Zero()));
  EXPECT_EQ(static_cast<const fcl::Sphered&>(*s).radius, 0.3);
  CollisionShape cyl;
  cyl.kind = ShapeKind::cylinder;
  cyl.size = {0.05, 0.4, 0};
  const auto c = make_fcl_geometry(cyl);
  ASSERT_EQ(c->getNodeType(), fcl::GEOM_CYLINDER);
  EXPECT_EQ(static_cast<const fcl::Cylinderd&>(*c).lz, 0.4);
  // A cylinder is centred along z: a ball at z = 0.19 touches it, one at x = 0.07 does not.
  const ShapeGeometry cg = geometry(cyl), ball = geometry(sphere(0.015, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(shapes_collide(cg, core::Pose::Identity(), ball,
                             core::Pose(Eigen::Translation3d(0, 0, 0.21))));
  EXPECT_FALSE(shapes_collide(cg, core::Pose::Identity(), ball,
                              core::Pose(Eigen::Translation3d(0.07, 0, 0))));
  // A mesh: a 0.1 m cube as triangles. Its surface collides; a ball well outside does not.
  CollisionShape mesh;
  mesh.kind = ShapeKind::mesh;
  mesh.mesh = std::make_shared<core::Mesh>(core::make_box(Eigen::Vector3d::Constant(0.1)));
  const auto m = make_fcl_geometry(mesh);
  ASSERT_EQ(m->getObjectType(), fcl::OT_BVH);
  EXPECT_EQ(static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(*m).num_tris, 12);
  const ShapeGeometry mg = geometry(mesh);
  EXPECT_NEAR(mg.radius_m, 0.05 * std::sqrt(3.0), 1e-6);
  EXPECT_TRUE(shapes_collide(mg, core::Pose::Identity(), ball,
                             core::Pose(Eigen::Translation3d(0.06, 0, 0))));
  EXPECT_FALSE(shapes_collide(mg, core::Pose::Identity(), ball,
                              core::Pose(Eigen::Translation3d(0.08, 0, 0))));
}

TEST(FclGeometry, BadShapes) {
  EXPECT_THROW_WITH(make_fcl_geometry(sphere(0, Eigen::Vector3d::Zero())), std::invalid_argument,
                    "[wsm::robot::make_fcl_geometry] sphere radius=0 must be finite and > 0");
  CollisionShape box;
  box.kind = ShapeKind::box;
  box.size = {0.1, std::numeric_limits<double>::quiet_NaN(), 0.1};
  EXPECT_THROW_WITH(make_fcl_geometry(box), std::invalid_argument, "box side=nan");
  CollisionShape mesh;
  mesh.kind = ShapeKind::mesh;
  EXPECT_THROW_WITH(make_fcl_geometry(mesh), std::invalid_argument,
                    "a mesh shape needs a mesh with triangles");
}

TEST(FclGeometry, LinkSphereBoundsItsShapes) {
  const RobotModel m = RobotModel::builtin();
  for (const RobotLink& link : m.links()) {
    const LinkGeometry g = make_link_geometry(link);
    for (const ShapeGeometry& s : g.shapes) {
      EXPECT_LE((s.centre_link - g.centre_link).norm() + s.radius_m, g.radius_m + 1e-12)
          << link.name;
    }
  }
}

TEST(SelfCollision, BuiltinPairRule) {
  const RobotModel m = RobotModel::builtin();
  // 11 links with shapes: 55 pairs. Out: 6 within the rigid body link_7 + hand + 2 fingers,
  // 6 between consecutive links 0..6, 4 between link_6 and that body. Nothing touches at the
  // reference (q = 0, the centre of the symmetric limits), so 39 remain.
  EXPECT_EQ(m.self_collision_pairs().size(), 39u);
  const auto has = [&](const char* a, const char* b) {
    const std::pair<int, int> p(m.link_index(a), m.link_index(b));
    const auto& pairs = m.self_collision_pairs();
    return std::find(pairs.begin(), pairs.end(), p) != pairs.end();
  };
  EXPECT_FALSE(has("wsm_link_3", "wsm_link_4"));
  EXPECT_FALSE(has("wsm_link_6", "wsm_hand"));
  EXPECT_TRUE(has("wsm_link_5", "wsm_hand"));
  EXPECT_TRUE(has("wsm_link_0", "wsm_finger_left"));
}

TEST(SelfCollision, BuiltinFreeConfigurations) {
  const RobotModel m = RobotModel::builtin();
  const SelfCollisionChecker checker(m);
  std::vector<core::Pose> poses;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  m.link_poses(q, poses);
  EXPECT_FALSE(checker.collides(poses));
  // The wrist at either limit clears the forearm; the elbow at its limit too.
  for (const double q6 : {-120.0, 120.0}) {
    q[5] = q6 * kDeg;
    m.link_poses(q, poses);
    EXPECT_FALSE(checker.collides(poses))
        << checker.first_collision(poses).name_a << " " << checker.first_collision(poses).name_b;
  }
  q.setZero();
  q[3] = 120 * kDeg;
  m.link_poses(q, poses);
  EXPECT_FALSE(checker.collides(poses));
  EXPECT_FALSE(checker.first_collision(poses).collides);
}

TEST(SelfCollision, BuiltinFoldedOntoItsBase) {
  const RobotModel m = RobotModel::builtin();
  const SelfCollisionChecker checker(m);
  // Shoulder forward 80°, elbow at its 120° limit, wrist 100°: the arm folds back and the hand
  // comes down onto link_1 (its axis is the base's z axis, z from 0.1575 to 0.3375, radius 0.07).
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[1] = 80 * kDeg;
  q[3] = 120 * kDeg;
  q[5] = 100 * kDeg;
  ASSERT_TRUE(m.within_limits(q));
  std::vector<core::Pose> poses;
  m.link_poses(q, poses);
  // By geometry: both fingertips (the inner faces' corners at the TCP, ±42.5 mm along its y)
  // lie inside link_1's cylinder.
  const core::Pose T_link1_tcp = poses[m.link_index("wsm_link_1")].inverse() * m.tcp_pose(q);
  for (const double side : {-1.0, 1.0}) {
    const Eigen::Vector3d tip = T_link1_tcp * Eigen::Vector3d(0, side * 0.0425, 0);
    EXPECT_LT(tip.head<2>().norm(), 0.07) << tip.transpose();
    EXPECT_GT(tip.z(), 0.0);
    EXPECT_LT(tip.z(), 0.18);
  }
  EXPECT_TRUE(checker.collides(poses));
  const SelfCollision hit = checker.first_collision(poses);
  ASSERT_TRUE(hit.collides);
  EXPECT_THAT(hit.name_a, testing::AnyOf("wsm_link_0", "wsm_link_1"));
  EXPECT_TRUE(m.links()[hit.link_b].gripper) << hit.name_b;
}

TEST(SelfCollision, BadPoses) {
  const RobotModel m = RobotModel::builtin();
  const SelfCollisionChecker checker(m);
  EXPECT_THROW_WITH(checker.collides(std::vector<core::Pose>(3)), std::invalid_argument,
                    "[wsm::robot::SelfCollisionChecker::collides] link_poses has 3 poses, the "
                    "model has 11 links");
}

TEST(SelfCollision, PandaAdjacentAndFilteredPairsDoNotCount) {
  WSM_REQUIRE_DATA(urdf, robot_test::kPandaUrdf);
  const RobotModel m = RobotModel::load_urdf(urdf);
  const auto has = [&](const char* a, const char* b) {
    const std::pair<int, int> p(m.link_index(a), m.link_index(b));
    const auto& pairs = m.self_collision_pairs();
    return std::find(pairs.begin(), pairs.end(), p) != pairs.end();
  };
  // The Panda's spheres overlap at every joint; parent and child are not checked.
  EXPECT_FALSE(has("panda_link1", "panda_link2"));
  EXPECT_FALSE(has("panda_link6", "panda_link7"));
  EXPECT_FALSE(has("panda_link7", "panda_hand"));  // link7 → link8 → hand: one rigid body
  // Drake's collision filter groups link5-link7 and link6-link8.
  EXPECT_FALSE(has("panda_link5", "panda_link7"));
  EXPECT_FALSE(has("panda_link6", "panda_link8"));
  EXPECT_FALSE(has("panda_hand", "panda_leftfinger"));
  EXPECT_TRUE(has("panda_link0", "panda_link2"));
  EXPECT_TRUE(has("panda_link5", "panda_hand"));
  const SelfCollisionChecker checker(m);
  std::vector<core::Pose> poses;
  // Franka's "ready" pose is free.
  Eigen::VectorXd ready(7);
  ready << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  m.link_poses(ready, poses);
  EXPECT_FALSE(checker.collides(poses))
      << checker.first_collision(poses).name_a << " " << checker.first_collision(poses).name_b;
  // At q = 0 (clamped: joint 4 at -0.0698) the hand hangs down beside link 5 and touches it.
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  zero[3] = -0.0698;
  m.link_poses(zero, poses);
  const SelfCollision hit = checker.first_collision(poses);
  EXPECT_TRUE(hit.collides);
  EXPECT_EQ(hit.name_a, "panda_link5");
}

TEST(SelfCollision, IiwaWristGroupIsFiltered) {
  WSM_REQUIRE_DATA(urdf, robot_test::kIiwaSpheresUrdf);
  const RobotModel m = RobotModel::load_urdf(urdf);
  const std::pair<int, int> wrist(m.link_index("iiwa_link_5"), m.link_index("iiwa_link_7"));
  const auto& pairs = m.self_collision_pairs();
  EXPECT_EQ(std::find(pairs.begin(), pairs.end(), wrist), pairs.end());
  const SelfCollisionChecker checker(m);
  std::vector<core::Pose> poses;
  m.link_poses(Eigen::VectorXd::Zero(7), poses);
  EXPECT_FALSE(checker.collides(poses));
}

}  // namespace
}  // namespace wsm::robot
