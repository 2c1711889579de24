// SPDX-License-Identifier: BSD-3-Clause
// The arm checker with the built-in arm: validity against the joint limits, the world and
// itself; the displacement bound against the actual motion of every link's bounding-box
// corners (the property that makes the exact motion check exact); clearance against boxes at
// known distances.
#include <gtest/gtest.h>

#include <random>

#include "plan/plan_scenes.h"
#include "support/test_support.h"
#include "wsm/plan/arm_checker.h"
#include "wsm/robot/fcl_geometry.h"
#include "wsm/robot/self_collision.h"

namespace wsm::plan {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

const octree::LocalitySphere kSphere{};

// Only a floor 1 m below the base.
scene::WorkspaceModel floor_only() {
  scene::WorkspaceModel m;
  m.planes.push_back({"floor", test::floor_plane(-1.0)});
  return m;
}

class ArmCheck : public ::testing::Test {
 protected:
  const robot::RobotModel arm = robot::RobotModel::builtin();
  const VectorXd q_ref = arm.reference_configuration();

  [[nodiscard]] core::Pose link_pose(const VectorXd& q, const std::string& name) const {
    std::vector<core::Pose> poses;
    arm.link_poses(q, poses);
    return poses[static_cast<std::size_t>(arm.link_index(name))];
  }
  [[nodiscard]] bool names_a_link(const std::string& what) const {
    for (const robot::RobotLink& l : arm.links()) {
      if (what.find("link " + l.name + " ") != std::string::npos) return true;
    }
    return false;
  }
};

TEST_F(ArmCheck, ReferenceIsValidAndLimitsAreChecked) {
  const CollisionWorld world(floor_only(), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  ASSERT_EQ(arm.dof(), 7);
  StateCollision why;
  EXPECT_TRUE(checker.valid(q_ref, {}, &why)) << why.what;
  EXPECT_EQ(why.kind, StateCollision::Kind::none);
  EXPECT_TRUE(checker.valid(q_ref, {}));

  VectorXd q = q_ref;
  q[1] = arm.upper()[1] + 0.1;
  EXPECT_FALSE(checker.valid(q, {}, &why));
  EXPECT_EQ(why.kind, StateCollision::Kind::joint_limits);
  q[1] = arm.lower()[1] - 1e-6;
  EXPECT_FALSE(checker.valid(q, {}, &why));
  EXPECT_EQ(why.kind, StateCollision::Kind::joint_limits);
  q[1] = arm.lower()[1];  // on the limit: inside
  EXPECT_TRUE(checker.valid(q, {}, &why)) << why.what;
  q[1] = std::nan("");
  EXPECT_FALSE(checker.valid(q, {}, &why));
  EXPECT_EQ(why.kind, StateCollision::Kind::joint_limits);
  EXPECT_FALSE(checker.valid(VectorXd::Zero(6), {}, &why));
  EXPECT_EQ(why.kind, StateCollision::Kind::joint_limits);
}

TEST_F(ArmCheck, BoxAtTheTcpIsAWorldCollision) {
  scene::WorkspaceModel m = floor_only();
  const core::Pose T_world_base = test::pose_at(Vector3d(0.2, -0.1, 0.3), 0.4);
  {
    const CollisionWorld empty(m, -1, kSphere);
    const ArmChecker probe(arm, empty, T_world_base);
    // At the TCP (between the fingertips), wider across the jaws (TCP y) than their 8.5 cm
    // opening: it reaches into both fingers. (A 5 cm box there fits between them.)
    m.objects.push_back(test::box_object(1, "box", Vector3d(0.05, 0.1, 0.05), probe.tcp_world(q_ref)));
  }
  const CollisionWorld world(m, -1, kSphere);
  const ArmChecker checker(arm, world, T_world_base);
  StateCollision why;
  EXPECT_FALSE(checker.valid(q_ref, {}, &why));
  EXPECT_EQ(why.kind, StateCollision::Kind::world);
  EXPECT_TRUE(names_a_link(why.what)) << why.what;
  EXPECT_NE(why.what.find("object 1 (box)"), std::string::npos) << why.what;
  EXPECT_LE(checker.clearance(q_ref, {}), 0.0);

  // The same box as the target, and the target left out (the final approach): valid.
  const CollisionWorld with_target(m, 0, kSphere);
  const ArmChecker approach(arm, with_target, T_world_base);
  EXPECT_FALSE(approach.valid(q_ref, {.with_target = true}));
  EXPECT_TRUE(approach.valid(q_ref, {.with_target = false}, &why)) << why.what;
  EXPECT_DOUBLE_EQ(approach.clearance(q_ref, {.with_target = false}), ArmCheckParams{}.clearance_cap_m);

  // tcp_world is the base pose times the model's TCP.
  const core::Pose expected = T_world_base * arm.tcp_pose(q_ref);
  EXPECT_LT((checker.tcp_world(q_ref).matrix() - expected.matrix()).norm(), 1e-12);
}

TEST_F(ArmCheck, LinksFixedToTheBaseAreNotChecked) {
  // A slab around the base link (z in [0, 0.14]) below link 1 (from z = 0.1575): the robot
  // stands where it was placed. Raised into link 1, it collides.
  scene::WorkspaceModel m = floor_only();
  m.objects.push_back(test::box_object(1, "mount", Vector3d(0.4, 0.4, 0.1), test::pose_at(Vector3d(0, 0, 0.05))));
  const CollisionWorld world(m, -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  StateCollision why;
  EXPECT_TRUE(checker.valid(q_ref, {}, &why)) << why.what;
  m.objects[0] = test::box_object(1, "mount", Vector3d(0.4, 0.4, 0.1), test::pose_at(Vector3d(0, 0, 0.14)));
  const CollisionWorld raised(m, -1, kSphere);
  const ArmChecker checker2(arm, raised, core::Pose::Identity());
  EXPECT_FALSE(checker2.valid(q_ref, {}, &why));
  EXPECT_EQ(why.kind, StateCollision::Kind::world);
  EXPECT_NE(why.what.find("link wsm_link_1 touches object 1 (mount)"), std::string::npos) << why.what;
}

// The arm standing wholly inside a large object (a 4 m cube around the robot) touches none of
// its triangles: the inside test of every shape's centre makes it invalid, at no clearance.
TEST_F(ArmCheck, ArmInsideALargeObjectIsInvalid) {
  scene::WorkspaceModel m = floor_only();
  m.objects.push_back(test::box_object(1, "room-sized box", Vector3d::Constant(4.0), test::pose_at(Vector3d(0, 0, 0.5))));
  const CollisionWorld world(m, -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  EXPECT_FALSE(checker.valid(q_ref, {}));
  EXPECT_LE(checker.clearance(q_ref, {}), 0.0);
}

TEST_F(ArmCheck, SelfCollisionAgreesWithTheRobotsChecker) {
  const CollisionWorld world(floor_only(), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  ArmCheckParams no_self;
  no_self.self_collision = false;
  const ArmChecker unchecked(arm, world, core::Pose::Identity(), no_self);
  const robot::SelfCollisionChecker self(arm);
  std::mt19937_64 rng(11);
  std::vector<core::Pose> poses;
  int colliding = 0;
  for (int k = 0; k < 400; ++k) {
    VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = std::uniform_real_distribution<double>(arm.lower()[i], arm.upper()[i])(rng);
    arm.link_poses(q, poses);
    const robot::SelfCollision sc = self.first_collision(poses);
    StateCollision why;
    const bool ok = checker.valid(q, {}, &why);
    // The floor is out of reach: the only reason left is the arm itself.
    EXPECT_EQ(ok, !sc.collides) << "k=" << k;
    if (sc.collides) {
      ++colliding;
      EXPECT_EQ(why.kind, StateCollision::Kind::self);
      EXPECT_EQ(why.what, "link " + sc.name_a + " touches link " + sc.name_b);
    }
    EXPECT_TRUE(unchecked.valid(q, {}));
  }
  EXPECT_GT(colliding, 0);  // the sample holds some folded configurations
}

// The corners of every link shape's bounding box (link frame), per link.
std::vector<std::pair<int, Vector3d>> shape_corners(const robot::RobotModel& arm) {
  std::vector<std::pair<int, Vector3d>> out;
  const std::vector<robot::RobotLink>& links = arm.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    for (const robot::CollisionShape& s : links[i].shapes) {
      fcl::CollisionObjectd o(robot::make_fcl_geometry(s));
      o.computeAABB();
      const fcl::AABBd box = o.collisionGeometry()->aabb_local;
      for (int k = 0; k < 8; ++k) {
        const Vector3d p((k & 1) ? box.max_.x() : box.min_.x(), (k & 2) ? box.max_.y() : box.min_.y(),
                         (k & 4) ? box.max_.z() : box.min_.z());
        out.emplace_back(static_cast<int>(i), s.T_link_shape * p);
      }
    }
  }
  return out;
}

// The farthest any of `points` (each on a link) or the TCP origin moves from qa to q.
double largest_displacement(const robot::RobotModel& arm, const std::vector<std::pair<int, Vector3d>>& points,
                            const VectorXd& qa, const VectorXd& q, const core::Pose* T_tcp_extra = nullptr,
                            const std::vector<Vector3d>* extra = nullptr) {
  std::vector<core::Pose> pa, pq;
  arm.link_poses(qa, pa);
  arm.link_poses(q, pq);
  double worst = (arm.tcp_pose(q).translation() - arm.tcp_pose(qa).translation()).norm();
  for (const auto& [link, p] : points) {
    const auto l = static_cast<std::size_t>(link);
    worst = std::max(worst, (pq[l] * p - pa[l] * p).norm());
  }
  if (T_tcp_extra && extra) {
    const core::Pose Ta = arm.tcp_pose(qa) * *T_tcp_extra, Tq = arm.tcp_pose(q) * *T_tcp_extra;
    for (const Vector3d& p : *extra) worst = std::max(worst, (Tq * p - Ta * p).norm());
  }
  return worst;
}

TEST_F(ArmCheck, DisplacementBoundIsAnUpperBound) {
  const CollisionWorld world(floor_only(), -1, kSphere);
  const ArmChecker checker(arm, world, test::pose_at(Vector3d(1, 2, 0.5), 1.0));
  const auto corners = shape_corners(arm);
  ASSERT_GT(corners.size(), 8u * 10);
  // A held box 5 × 5 × 10 cm, 3 cm beyond the TCP.
  const core::Mesh held_mesh = core::make_box(Vector3d(0.05, 0.05, 0.1));
  const core::Pose T_tcp_held = test::pose_at(Vector3d(0.01, 0, 0.03), 0.3);
  const HeldObject held = HeldObject::from_mesh(held_mesh, T_tcp_held);
  EXPECT_NEAR(held.radius_m, std::sqrt(0.025 * 0.025 * 2 + 0.05 * 0.05), 1e-6);
  std::vector<Vector3d> held_corners;
  for (const Eigen::Vector3f& v : held_mesh.vertices) held_corners.push_back(v.cast<double>());
  const CheckMode holding{.with_target = false, .held = &held};

  std::mt19937_64 rng(7);
  double worst_ratio = 0;
  for (int pair = 0; pair < 50; ++pair) {
    VectorXd qa(7), qb(7);
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> u(arm.lower()[i], arm.upper()[i]);
      qa[i] = u(rng);
      qb[i] = u(rng);
    }
    EXPECT_DOUBLE_EQ(checker.displacement_bound(qa, qa, {}), 0.0);
    EXPECT_NEAR(checker.displacement_bound(qa, qb, {}), checker.displacement_bound(qb, qa, {}), 1e-12);
    for (int k = 1; k <= 20; ++k) {
      const double t = k / 20.0;
      const VectorXd q = qa + t * (qb - qa);
      const double bound = checker.displacement_bound(qa, q, {});
      EXPECT_NEAR(bound, t * checker.displacement_bound(qa, qb, {}), 1e-9);
      const double actual = largest_displacement(arm, corners, qa, q);
      EXPECT_LE(actual, bound + 1e-12) << "pair " << pair << " t=" << t;
      worst_ratio = std::max(worst_ratio, actual / bound);
      const double bound_held = checker.displacement_bound(qa, q, holding);
      EXPECT_GE(bound_held, bound);
      const double actual_held = largest_displacement(arm, corners, qa, q, &T_tcp_held, &held_corners);
      EXPECT_LE(actual_held, bound_held + 1e-12) << "pair " << pair << " t=" << t;
    }
  }
  EXPECT_GT(worst_ratio, 0.1);  // an upper bound, not an absurd one
}

TEST_F(ArmCheck, DisplacementBoundIsTightForTheStretchedArmTurning) {
  // Joint 1 turning the horizontally stretched arm by δ: the fingertips, about 1.2 m from
  // the axis, move by about 1.2 δ; the bound adds only the chain's small offsets.
  const CollisionWorld world(floor_only(), -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  const VectorXd qa = test::stretched(0.0), qb = test::stretched(0.01);
  const double actual = largest_displacement(arm, shape_corners(arm), qa, qb);
  const double bound = checker.displacement_bound(qa, qb, {});
  EXPECT_LE(actual, bound);
  EXPECT_GT(actual, 0.011);
  EXPECT_LT(bound, 1.3 * actual);
}

TEST_F(ArmCheck, TcpStaysInTheReachSphere) {
  const CollisionWorld world(floor_only(), -1, kSphere);
  const core::Pose T_world_base = test::pose_at(Vector3d(0.3, -0.2, 0.74), -0.7);
  const ArmChecker checker(arm, world, T_world_base);
  // The centre on joint 1's axis, 0.1575 above the base.
  EXPECT_LT((checker.reach_centre() - T_world_base * Vector3d(0, 0, 0.1575)).norm(), 1e-9);
  std::mt19937_64 rng(5);
  double farthest = 0;
  for (int k = 0; k < 2000; ++k) {
    VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = std::uniform_real_distribution<double>(arm.lower()[i], arm.upper()[i])(rng);
    farthest = std::max(farthest, (checker.tcp_world(q).translation() - checker.reach_centre()).norm());
  }
  // Stretched straight up, the TCP is as far as it gets.
  const double straight = (checker.tcp_world(q_ref).translation() - checker.reach_centre()).norm();
  EXPECT_LE(farthest, checker.reach_radius_m() + 1e-9);
  EXPECT_LE(straight, checker.reach_radius_m() + 1e-9);
  EXPECT_GT(straight, checker.reach_radius_m() - 0.01);  // and the radius is that far
}

TEST_F(ArmCheck, ClearanceIsCappedAndMeasured) {
  const double cap = ArmCheckParams{}.clearance_cap_m;
  {
    // Nothing within 1 m: the cap.
    const CollisionWorld world(floor_only(), -1, kSphere);
    const ArmChecker checker(arm, world, core::Pose::Identity());
    EXPECT_DOUBLE_EQ(checker.clearance(q_ref, {}), cap);
    EXPECT_DOUBLE_EQ(checker.clearance(test::stretched(0.3), {}), cap);
    ArmCheckParams p;
    p.clearance_cap_m = 0.2;
    const ArmChecker wide(arm, world, core::Pose::Identity(), p);
    EXPECT_DOUBLE_EQ(wide.clearance(q_ref, {}), 0.2);
  }
  // The hand's wrist box spans x in [−0.035, 0.035], z in [0, 0.1] of the hand frame; a box
  // whose face is d = 2 cm beyond it, over z in [0.03, 0.08]. Every other link is farther:
  // the palm (x ≤ 0.03, z ≥ 0.1) 2.5 cm, the flange (z ≤ 0) 3 cm.
  for (const double d : {0.02, 0.01, 0.004}) {
    const core::Pose T_hand = link_pose(q_ref, "wsm_hand");
    scene::WorkspaceModel m = floor_only();
    core::Pose T_box = T_hand;
    T_box.translation() = T_hand * Vector3d(0.035 + d + 0.05, 0, 0.055);
    m.objects.push_back(test::box_object(1, "box", Vector3d(0.1, 0.1, 0.05), T_box));
    const CollisionWorld world(m, -1, kSphere);
    const ArmChecker checker(arm, world, core::Pose::Identity());
    const double c = checker.clearance(q_ref, {});
    EXPECT_GT(c, 0) << "d=" << d;
    EXPECT_LE(c, d + 1e-3) << "d=" << d;
    EXPECT_GE(c, d - 1e-3) << "d=" << d;  // the distance is measured, not merely bounded
    EXPECT_TRUE(checker.valid(q_ref, {}));
  }
}

TEST_F(ArmCheck, HeldObjectIsChecked) {
  // A 5 × 5 × 10 cm box held between the fingers, centred 2 cm behind the TCP (which is at
  // the fingertips): it spans z in [−0.07, 0.03] of the TCP frame. A plate 4 mm thick across
  // the approach at z in [0.038, 0.042]: 8 mm beyond the box, 38 mm beyond the fingertips.
  const core::Mesh mesh = core::make_box(Vector3d(0.05, 0.05, 0.1));
  const HeldObject held = HeldObject::from_mesh(mesh, test::pose_at(Vector3d(0, 0, -0.02)));
  const CollisionWorld empty(floor_only(), -1, kSphere);
  const ArmChecker probe(arm, empty, core::Pose::Identity());
  const VectorXd q = test::stretched(0.0);  // the TCP's z along the world's +x
  const core::Pose T_tcp = probe.tcp_world(q);
  ASSERT_GT(T_tcp.linear().col(2).x(), 0.999);
  scene::WorkspaceModel m = floor_only();
  m.objects.push_back(test::box_object(2, "plate", Vector3d(0.004, 0.2, 0.2),
                                       test::pose_at(T_tcp * Vector3d(0, 0, 0.04))));
  const CollisionWorld world(m, -1, kSphere);
  const ArmChecker checker(arm, world, core::Pose::Identity());
  StateCollision why;
  EXPECT_TRUE(checker.valid(q, {}, &why)) << why.what;  // the hand alone: clear
  EXPECT_TRUE(checker.valid(q, {.with_target = false, .held = &held}, &why)) << why.what;
  const HeldObject longer = HeldObject::from_mesh(core::make_box(Vector3d(0.05, 0.05, 0.14)), test::pose_at(Vector3d(0, 0, -0.02)));
  EXPECT_FALSE(checker.valid(q, {.with_target = false, .held = &longer}, &why));
  EXPECT_EQ(why.kind, StateCollision::Kind::held);
  EXPECT_EQ(why.what, "the held object touches object 2 (plate)");
  EXPECT_LE(checker.clearance(q, {.with_target = false, .held = &longer}), 0.0);
  EXPECT_NEAR(checker.clearance(q, {.with_target = false, .held = &held}), 0.038 - 0.03, 1e-3);
}

TEST_F(ArmCheck, BadInputsThrow) {
  const CollisionWorld world(floor_only(), -1, kSphere);
  core::Pose bad = core::Pose::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW_WITH(ArmChecker(arm, world, bad), std::invalid_argument, "T_world_base");
  core::Pose scaled = core::Pose::Identity();
  scaled.linear() *= 1.1;
  EXPECT_THROW_WITH(ArmChecker(arm, world, scaled), std::invalid_argument, "T_world_base");
  ArmCheckParams p;
  p.clearance_cap_m = 0;
  EXPECT_THROW_WITH(ArmChecker(arm, world, core::Pose::Identity(), p), std::invalid_argument, "clearance_cap_m");
  EXPECT_THROW_WITH(HeldObject::from_mesh(core::Mesh{}, core::Pose::Identity()), std::invalid_argument, "no triangles");
  EXPECT_THROW_WITH(HeldObject::from_mesh(core::make_box(Vector3d::Constant(0.05)), scaled), std::invalid_argument,
                    "T_tcp_object");
}

}  // namespace
}  // namespace wsm::plan
