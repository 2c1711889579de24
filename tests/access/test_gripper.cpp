// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <limits>

#include "wsm/access/gripper.h"

namespace wsm::access {
namespace {

TEST(Gripper, BoxesWhereTheParamsPutThem) {
  GripperParams p;
  const core::Mesh m = parallel_jaw_mesh(p, 0.05);
  const core::Bounds3 b = m.bounds();
  ASSERT_TRUE(b.valid);
  // Fingertips at z = 0; the wrist ends finger + palm + wrist behind them.
  EXPECT_NEAR(b.max.z(), 0.0, 1e-6);
  EXPECT_NEAR(b.min.z(), -(p.finger_length_m + p.palm_depth_m + p.wrist_length_m), 1e-6);
  // The palm spans the fully open fingers along y.
  EXPECT_NEAR(b.max.y(), 0.5 * p.max_opening_m + p.finger_thickness_m, 1e-6);
  EXPECT_NEAR(b.max.x(), 0.5 * p.wrist_size_m, 1e-6);
  // The inner finger faces are the opening apart: no vertex of a finger lies inside.
  for (const Eigen::Vector3f& v : m.vertices) {
    if (v.z() > -p.finger_length_m + 1e-6f) {
      EXPECT_GE(std::abs(v.y()), 0.025f - 1e-6f);
    }
  }
  EXPECT_EQ(m.triangles.size(), 4u * 12u);
  p.wrist_length_m = 0;
  EXPECT_EQ(parallel_jaw_mesh(p, 0.05).triangles.size(), 3u * 12u);
}

TEST(Gripper, BadParams) {
  GripperParams p;
  EXPECT_THROW(parallel_jaw_mesh(p, 0), std::invalid_argument);
  EXPECT_THROW(parallel_jaw_mesh(p, p.max_opening_m + 0.001), std::invalid_argument);
  EXPECT_THROW(parallel_jaw_mesh(p, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  p.finger_width_m = 0;
  EXPECT_THROW(parallel_jaw_mesh(p, 0.05), std::invalid_argument);
  p = {};
  p.wrist_length_m = -0.1;
  EXPECT_THROW(parallel_jaw_mesh(p, 0.05), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::access
