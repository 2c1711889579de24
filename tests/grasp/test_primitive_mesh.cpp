// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/primitive_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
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

// extent_along against the spread of the surface mesh's vertices along random directions
// (the mesh's polygons sit within 1 % of the round surfaces).
TEST(ExtentAlong, MatchesTheSurfaceMeshAlongAnyDirection) {
  std::srand(3);
  for (const Primitive& p : {posed(PrimitiveType::box, {0.06, 0.1, 0.15}), posed(PrimitiveType::cylinder, {0.068, 0.068, 0.1}),
                             posed(PrimitiveType::sphere, {0.07, 0.07, 0.07})}) {
    const core::Mesh m = primitive_mesh(p);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d d = Eigen::Vector3d::Random() * 3;  // not unit: normalised inside
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Eigen::Vector3f& v : m.vertices) {
        lo = std::min(lo, d.normalized().dot(v.cast<double>()));
        hi = std::max(hi, d.normalized().dot(v.cast<double>()));
      }
      EXPECT_NEAR(extent_along(p, d), hi - lo, 0.01 * (hi - lo)) << to_string(p.type) << " along " << d.transpose();
      EXPECT_GE(extent_along(p, d), hi - lo - 1e-6);  // the mesh is inscribed (float vertices)
    }
  }
  // Along the box's own axes, its sizes.
  const Primitive box = posed(PrimitiveType::box, {0.06, 0.1, 0.15});
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(extent_along(box, box.T_frame_primitive.linear().col(a)), box.size[a], 1e-12);
  EXPECT_EQ(extent_along(box, Eigen::Vector3d::Zero()), 0.0);
  EXPECT_EQ(extent_along(box, Eigen::Vector3d(std::nan(""), 0, 1)), 0.0);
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
