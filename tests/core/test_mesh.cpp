// SPDX-License-Identifier: BSD-3-Clause
#include "support/test_support.h"
#include "wsm/core/mesh.h"

namespace wsm::core {
namespace {

// A unit square in z = 0 made of two counter-clockwise triangles (seen from +z).
Mesh unit_square() {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(Mesh, VertexNormalsOfAFlatSquarePointUp) {
  Mesh m = unit_square();
  m.compute_vertex_normals();
  ASSERT_EQ(m.normals.size(), 4u);
  for (const auto& n : m.normals) EXPECT_NEAR((n - Eigen::Vector3f::UnitZ()).norm(), 0, 1e-6);
}

TEST(Mesh, ScaleAndBounds) {
  Mesh m = unit_square();
  m.scale(0.001f);
  const Bounds3 b = m.bounds();
  ASSERT_TRUE(b.valid);
  EXPECT_NEAR(b.max.x(), 0.001, 1e-9);
  EXPECT_NEAR(b.max.y(), 0.001, 1e-9);
}

TEST(Mesh, BadIndicesAndAttributesAreReported) {
  Mesh m = unit_square();
  EXPECT_NO_THROW(m.check_consistent("t"));
  m.triangles.push_back({0, 1, 4});
  EXPECT_THROW_WITH(m.check_consistent("t"), std::invalid_argument, "indexes vertex 4");
  m = unit_square();
  m.colors.resize(3);
  EXPECT_THROW_WITH(m.check_consistent("t"), std::invalid_argument, "colors has 3");
  m = unit_square();
  m.vertices[2].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW_WITH(m.check_consistent("t"), std::invalid_argument, "vertex 2 is not finite");
}

TEST(Mesh, DegenerateTriangleGivesZeroNormalNotNaN) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};  // collinear: zero area
  m.triangles = {{0, 1, 2}};
  m.compute_vertex_normals();
  for (const auto& n : m.normals) EXPECT_EQ(n, Eigen::Vector3f::Zero());
}

}  // namespace
}  // namespace wsm::core
