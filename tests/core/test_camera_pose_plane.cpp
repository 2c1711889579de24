// SPDX-License-Identifier: BSD-3-Clause
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "support/test_support.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/plane.h"
#include "wsm/core/pose.h"

namespace wsm::core {
namespace {

const PinholeCamera kCam{525, 530, 319.5, 239.5, 640, 480};

TEST(PinholeCamera, ProjectInvertsBackProject) {
  for (double u : {0.0, 100.25, 639.0}) {
    for (double v : {0.0, 240.5, 479.0}) {
      const Eigen::Vector3d p = kCam.back_project(u, v, 1.7);
      EXPECT_DOUBLE_EQ(p.z(), 1.7);
      const auto uv = kCam.project(p);
      ASSERT_TRUE(uv);
      EXPECT_NEAR(uv->x(), u, 1e-9);
      EXPECT_NEAR(uv->y(), v, 1e-9);
    }
  }
}

TEST(PinholeCamera, IntrinsicMatrixProjectsLikeProject) {
  const Eigen::Vector3d p(0.3, -0.2, 1.5);
  const Eigen::Vector3d h = kCam.intrinsic_matrix() * p;
  const auto uv = kCam.project(p);
  ASSERT_TRUE(uv);
  EXPECT_NEAR(h.x() / h.z(), uv->x(), 1e-12);
  EXPECT_NEAR(h.y() / h.z(), uv->y(), 1e-12);
}

TEST(PinholeCamera, PrincipalPointIsOnTheAxis) {
  // (cx, cy) back-projects onto the optical axis: x = y = 0.
  const Eigen::Vector3d p = kCam.back_project(kCam.cx, kCam.cy, 2.0);
  EXPECT_EQ(p, Eigen::Vector3d(0, 0, 2));
}

TEST(PinholeCamera, PointsBehindOrNotFiniteDoNotProject) {
  EXPECT_FALSE(kCam.project({0, 0, -1}));
  EXPECT_FALSE(kCam.project({0, 0, 0}));
  EXPECT_FALSE(kCam.project({std::nan(""), 0, 1}));
}

TEST(PinholeCamera, ValidateNamesTheBadValue) {
  PinholeCamera c = kCam;
  EXPECT_NO_THROW(c.validate("t"));
  c.fx = 0;
  EXPECT_THROW_WITH(c.validate("t"), std::invalid_argument, "fx=0");
  c = kCam;
  c.cy = std::nan("");
  EXPECT_THROW_WITH(c.validate("t"), std::invalid_argument, "cy=");
  c = kCam;
  c.far_m = c.near_m;
  EXPECT_THROW_WITH(c.validate("t"), std::invalid_argument, "far_m");
  c = kCam;
  c.width = 0;
  EXPECT_THROW_WITH(c.validate("t"), std::invalid_argument, "width=0");
}

TEST(PinholeCamera, HalfResolutionKeepsRays) {
  // A pixel centre u of the full image lies at (u + 0.5) / 2 - 0.5 in the half image; both
  // must see the same ray.
  const PinholeCamera h = kCam.scaled(0.5);
  EXPECT_EQ(h.width, 320);
  EXPECT_EQ(h.height, 240);
  const Eigen::Vector3d full = kCam.back_project(100, 50, 1.0);
  const Eigen::Vector3d half = h.back_project((100 + 0.5) / 2 - 0.5, (50 + 0.5) / 2 - 0.5, 1.0);
  EXPECT_NEAR((full - half).norm(), 0, 1e-12);
  EXPECT_THROW(kCam.scaled(0), std::invalid_argument);
}

TEST(Pose, QuaternionAndMatrixAgree) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Pose a = make_pose(Eigen::Vector3d(1, 2, 3), q);
  const Pose b = make_pose(q.toRotationMatrix(), Eigen::Vector3d(1, 2, 3));
  EXPECT_LT(rotation_error_rad(a, b), 1e-9);
  EXPECT_LT(translation_error_m(a, b), 1e-12);
  EXPECT_TRUE(is_rigid(a));
}

TEST(Pose, RotationErrorIsTheRelativeAngle) {
  const Pose a = Pose::Identity();
  Pose b = Pose::Identity();
  b.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(rotation_error_rad(a, b), std::numbers::pi / 2, 1e-12);
  b.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(rotation_error_rad(a, b), std::numbers::pi, 1e-7);
}

TEST(Pose, NamingRuleComposes) {
  // T_a_c = T_a_b * T_b_c maps a point of c into a.
  Pose T_a_b = make_pose(Eigen::Vector3d(1, 0, 0), Eigen::Quaterniond::Identity());
  Pose T_b_c = make_pose(Eigen::Vector3d(0, 2, 0), Eigen::Quaterniond::Identity());
  EXPECT_EQ((T_a_b * T_b_c) * Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(1, 2, 3));
}

TEST(Pose, NearRotationsAreOrthonormalisedAndOthersRejected) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r(0, 1) = 1e-4;  // a few digits of precision, as in dataset files
  EXPECT_TRUE(is_rigid(make_pose(r, Eigen::Vector3d::Zero()), 1e-12));
  EXPECT_THROW(make_pose(Eigen::Matrix3d::Zero().eval(), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(make_pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(0, 0, 0, 0)), std::invalid_argument);
  Pose bad = Pose::Identity();
  bad.linear() *= 2;
  EXPECT_FALSE(is_rigid(bad));
}

TEST(Plane, SignedDistanceAndProjection) {
  // The plane z = 0.75 with normal +z: n = (0,0,1), d = -0.75.
  const Plane p = Plane::from_point_normal({3, -2, 0.75}, {0, 0, 5});
  EXPECT_EQ(p.normal, Eigen::Vector3d::UnitZ());
  EXPECT_DOUBLE_EQ(p.offset, -0.75);
  EXPECT_DOUBLE_EQ(p.signed_distance({0, 0, 1}), 0.25);
  EXPECT_DOUBLE_EQ(p.signed_distance({9, 9, 0}), -0.75);
  EXPECT_EQ(p.project({1, 2, 5}), Eigen::Vector3d(1, 2, 0.75));
  const Plane flipped = p.oriented_towards({0, 0, -10});
  EXPECT_EQ(flipped.normal, -Eigen::Vector3d::UnitZ());
  EXPECT_GT(flipped.signed_distance({0, 0, -10}), 0);
}

// The bounds turn with the normal: the hull counter-clockwise seen from the new normal's side,
// the box's z along the new normal, right-handed, with the same centre and extents.
TEST(Plane, TurningTowardsAViewpointTurnsTheBounds) {
  Plane p = Plane::from_point_normal({0, 0, 0.75}, {0, 0, 1});
  p.has_bounds = true;
  p.bounds.hull = {{0, 0, 0.75}, {1, 0, 0.75}, {1, 2, 0.75}, {0, 2, 0.75}};  // CCW seen from +z
  p.bounds.T_frame_box.translation() = Eigen::Vector3d(0.5, 1, 0.75);
  p.bounds.half_extents_m = Eigen::Vector2d(1, 0.5);
  p.bounds.T_frame_box.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto winding = [](const Plane& q) {  // > 0: counter-clockwise seen from the normal
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    const auto& h = q.bounds.hull;
    for (std::size_t i = 0; i < h.size(); ++i) a += h[i].cross(h[(i + 1) % h.size()]);
    return a.dot(q.normal);
  };
  ASSERT_GT(winding(p), 0);
  const Plane same = p.oriented_towards({0, 0, 10});
  EXPECT_EQ(same.bounds.hull, p.bounds.hull);
  const Plane flipped = p.oriented_towards({0, 0, -10});
  EXPECT_GT(winding(flipped), 0);
  EXPECT_EQ(flipped.bounds.hull.size(), 4u);
  const Eigen::Matrix3d R = flipped.bounds.T_frame_box.linear();
  EXPECT_TRUE(R.col(2).isApprox(flipped.normal, 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(R.col(0).isApprox(p.bounds.T_frame_box.linear().col(0), 1e-12));
  EXPECT_EQ(flipped.bounds.T_frame_box.translation(), p.bounds.T_frame_box.translation());
  EXPECT_EQ(flipped.bounds.half_extents_m, p.bounds.half_extents_m);
  // Turned back, the original.
  const Plane back = flipped.oriented_towards({0, 0, 10});
  EXPECT_EQ(back.bounds.hull, p.bounds.hull);
  EXPECT_TRUE(back.bounds.T_frame_box.isApprox(p.bounds.T_frame_box, 1e-12));
}

TEST(Plane, DegenerateNormalIsRejected) {
  EXPECT_THROW_WITH(Plane::from_point_normal({0, 0, 0}, {0, 0, 0}), std::invalid_argument, "normal");
  EXPECT_THROW(Plane::from_point_normal({std::nan(""), 0, 0}, {0, 0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::core
