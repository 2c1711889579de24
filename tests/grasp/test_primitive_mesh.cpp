// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/primitive_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace wsm::grasp {
namespace {

Primitive posed(PrimitiveType type, const Eigen::Vector3d& size) {
  Primitive p;
  p.type = type;
  p.size = size;
  p.T_frame_primitive.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.T_frame_primitive.translation() = Eigen::Vector3d(0.3, -0.1, 0.8);
  return p;
}

// Every vertex lies on the primitive's analytic surface, and the surface spans its size.
void expect_on_surface(const Primitive& p, double tolerance_m) {
  const core::Mesh m = primitive_mesh(p);
  ASSERT_FALSE(m.triangles.empty());
  m.check_consistent("test");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Vector3f& v : m.vertices) {
    const Eigen::Vector3d q = v.cast<double>();
    EXPECT_LT(surface_distance(p, q), tolerance_m);
    const Eigen::Vector3d local = p.T_frame_primitive.inverse() * q;
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(hi[a] - lo[a], p.size[a], 0.01 * p.size[a]) << "axis " << a;
    EXPECT_NEAR(hi[a] + lo[a], 0, 1e-6) << "centred, axis " << a;
  }
}

TEST(PrimitiveMesh, BoxCylinderAndSphereLieOnTheirSurfaces) {
  expect_on_surface(posed(PrimitiveType::box, {0.16, 0.06, 0.21}), 1e-6);
  expect_on_surface(posed(PrimitiveType::cylinder, {0.068, 0.068, 0.1}), 1e-6);
  // A sphere's polygon has its vertices on the sphere; its bounds miss the poles by nothing
  // and the equator by at most the chord sag of 32 longitudes (0.5 %).
  expect_on_surface(posed(PrimitiveType::sphere, {0.1, 0.1, 0.1}), 1e-6);
}

TEST(PrimitiveMesh, BadInputsAreRejected) {
  Primitive p = posed(PrimitiveType::box, {0.1, 0.1, 0.1});
  p.size.y() = 0;
  EXPECT_THROW((void)primitive_mesh(p), std::invalid_argument);
  p.size.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)primitive_mesh(p), std::invalid_argument);
  p = posed(PrimitiveType::cylinder, {0.1, 0.1, 0.1});
  p.T_frame_primitive.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)primitive_mesh(p), std::invalid_argument);
  EXPECT_THROW((void)primitive_mesh(posed(PrimitiveType::sphere, {0.1, 0.1, 0.1}), 2), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::grasp
