// SPDX-License-Identifier: BSD-3-Clause
#include <numbers>

#include "support/test_support.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::core {
namespace {

// Volume by the divergence theorem: sum over triangles of a · (b × c) / 6. Positive only when
// the triangles wind counter-clockwise seen from outside.
double volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    v += m.vertices[t[0]].cast<double>().dot(m.vertices[t[1]].cast<double>().cross(m.vertices[t[2]].cast<double>()));
  }
  return v / 6;
}

TEST(MeshPrimitives, VolumesAndWinding) {
  EXPECT_NEAR(volume(make_box({0.2, 0.1, 0.05})), 0.2 * 0.1 * 0.05, 1e-9);
  // A polyhedral sphere/cylinder is slightly smaller than the smooth one: within 0.5 %.
  const double sphere = 4.0 / 3.0 * std::numbers::pi * 0.001;
  EXPECT_NEAR(volume(make_sphere(0.1, 128, 64)), sphere, 0.005 * sphere);
  const double can = std::numbers::pi * 0.04 * 0.04 * 0.12;
  EXPECT_NEAR(volume(make_cylinder(0.04, 0.12, 128)), can, 0.005 * can);
  for (const Mesh& m : {make_box({1, 2, 3}), make_sphere(1), make_cylinder(1, 2), make_rectangle(1, 2)}) {
    EXPECT_NO_THROW(m.check_consistent("primitive"));
  }
}

TEST(MeshPrimitives, CylinderStandsOnItsBase) {
  const Bounds3 b = make_cylinder(0.03, 0.1).bounds();
  EXPECT_NEAR(b.min.z(), 0, 1e-9);
  EXPECT_NEAR(b.max.z(), 0.1, 1e-7);
}

TEST(MeshPrimitives, AppendReindexes) {
  Mesh m = make_box({1, 1, 1});
  const std::size_t n = m.vertices.size();
  append_mesh(m, make_rectangle(1, 1));
  EXPECT_EQ(m.vertices.size(), n + 4);
  EXPECT_EQ(m.triangles.back()[0], n + 0);
  EXPECT_NO_THROW(m.check_consistent("append"));
  Mesh plain;
  plain.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  plain.triangles = {{0, 1, 2}};
  append_mesh(m, plain);  // no normals or UVs: the merged mesh drops them rather than misalign
  EXPECT_TRUE(m.normals.empty());
  EXPECT_NO_THROW(m.check_consistent("append"));
}

TEST(MeshPrimitives, DegenerateSizesAreRejected) {
  EXPECT_THROW(make_box({0, 1, 1}), std::invalid_argument);
  EXPECT_THROW(make_box({std::nan(""), 1, 1}), std::invalid_argument);
  EXPECT_THROW(make_sphere(1, 2, 2), std::invalid_argument);
  EXPECT_THROW(make_cylinder(-1, 1), std::invalid_argument);
  EXPECT_THROW(make_rectangle(1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::core
