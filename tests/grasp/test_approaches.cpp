// SPDX-License-Identifier: BSD-3-Clause
// Approach generation per primitive type against its definition: counts, right-handed grasp
// frames, a box's approaches coming from a face toward the box with x along the free edge, a
// cylinder's side approaches radial with x along the axis and its top ones along the axis, a
// sphere's radial; and bad parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.h"
#include "wsm/grasp/approaches.h"

namespace wsm::grasp {
namespace {

Primitive shape(PrimitiveType type, const Eigen::Vector3d& size) {
  Primitive p;
  p.type = type;
  p.size = size;
  return p;
}

void expect_frames(const std::vector<Approach>& approaches) {
  for (const Approach& a : approaches) {
    const Eigen::Matrix3d R = a.T_primitive_grasp.linear();
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

TEST(Approaches, BoxFacesAlongTheEdges) {
  const Eigen::Vector3d size(0.16, 0.06, 0.21);
  const auto a = primitive_approaches(shape(PrimitiveType::box, size));
  ASSERT_EQ(a.size(), 36u);  // 3 closing axes x 2 approach axes x 2 signs x 3 offsets
  expect_frames(a);
  for (const Approach& ap : a) {
    EXPECT_EQ(ap.kind, ApproachKind::box_face);
    const Eigen::Matrix3d R = ap.T_primitive_grasp.linear();
    // Every axis of the grasp frame is an edge direction of the box.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(R.col(c).cwiseAbs().maxCoeff(), 1.0, 1e-12);
    int close = 0, appr = 0;
    R.col(1).cwiseAbs().maxCoeff(&close);
    R.col(2).cwiseAbs().maxCoeff(&appr);
    EXPECT_NEAR(ap.half_width_m, size[close] / 2, 1e-12);
    // The centre sits 9 mm inside the face the approach comes from.
    const Eigen::Vector3d c = ap.T_primitive_grasp.translation();
    EXPECT_NEAR(-c[appr] * R(appr, 2), size[appr] / 2 - 0.009, 1e-12);
  }
}

TEST(Approaches, CylinderSideAndTop) {
  const auto a = primitive_approaches(shape(PrimitiveType::cylinder, {0.068, 0.068, 0.10}));
  ASSERT_EQ(a.size(), 8u * 3u + 4u * 2u);
  expect_frames(a);
  for (const Approach& ap : a) {
    const Eigen::Matrix3d R = ap.T_primitive_grasp.linear();
    EXPECT_NEAR(ap.half_width_m, 0.034, 1e-12);
    if (ap.kind == ApproachKind::cylinder_side) {
      EXPECT_NEAR(std::abs(R(2, 0)), 1.0, 1e-12);  // x along the axis
      EXPECT_NEAR(R(2, 2), 0.0, 1e-12);            // radial approach
    } else {
      EXPECT_EQ(ap.kind, ApproachKind::cylinder_top);
      EXPECT_NEAR(std::abs(R(2, 2)), 1.0, 1e-12);
    }
  }
}

TEST(Approaches, SphereRadial) {
  const auto a = primitive_approaches(shape(PrimitiveType::sphere, {0.06, 0.06, 0.06}));
  ASSERT_EQ(a.size(), 24u);
  expect_frames(a);
  for (const Approach& ap : a) {
    EXPECT_EQ(ap.kind, ApproachKind::sphere);
    EXPECT_TRUE(ap.T_primitive_grasp.translation().isZero(0));
  }
}

TEST(Approaches, BadParameters) {
  const Primitive box = shape(PrimitiveType::box, {0.05, 0.05, 0.05});
  ApproachParams p;
  p.around_steps = 0;
  EXPECT_THROW_WITH((void)primitive_approaches(box, p), std::invalid_argument, "around_steps=0");
  p = ApproachParams{};
  p.grip_depth_m = -1;
  EXPECT_THROW_WITH((void)primitive_approaches(box, p), std::invalid_argument, "grip_depth_m=-1");
  EXPECT_THROW_WITH((void)primitive_approaches(shape(PrimitiveType::box, {0.05, -0.05, 0.05})),
                    std::invalid_argument, "primitive's size");
  Primitive moved = box;
  moved.T_frame_primitive.translation().x() = std::nan("");
  EXPECT_THROW((void)primitive_approaches(moved), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::grasp
