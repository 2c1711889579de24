// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include "wsm/grasp/primitives.h"
#include "wsm/grasp/surface_samples.h"

namespace wsm::grasp {
namespace {

// Two triangles of a 2 × 1 m rectangle in z = 0, split unevenly: uniform sampling must follow
// area, not triangle count, so the mean lands at the rectangle's centre.
core::Mesh rectangle() {
  core::Mesh m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(SurfaceSamples, UniformOverTheAreaAndSeeded) {
  const auto pts = surface_samples(rectangle(), 20000, 3);
  ASSERT_EQ(pts.size(), 20000u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) {
    EXPECT_NEAR(p.z(), 0.0, 1e-9);
    EXPECT_GE(p.x(), -1e-9);
    EXPECT_LE(p.x(), 2 + 1e-9);
    mean += p;
  }
  mean /= 20000.0;
  EXPECT_NEAR(mean.x(), 1.0, 0.02);  // σ of the mean: 2/√12/√20000 ≈ 0.004
  EXPECT_NEAR(mean.y(), 0.5, 0.01);
  EXPECT_EQ(surface_samples(rectangle(), 100, 3), surface_samples(rectangle(), 100, 3));
  EXPECT_NE(surface_samples(rectangle(), 100, 3), surface_samples(rectangle(), 100, 4));
}

TEST(SurfaceSamples, BadMeshesSayWhy) {
  EXPECT_THROW((void)surface_samples(core::Mesh{}, 10), std::invalid_argument);
  EXPECT_THROW((void)surface_samples(rectangle(), 0), std::invalid_argument);
  core::Mesh flat = rectangle();
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};  // every triangle degenerate
  EXPECT_THROW((void)surface_samples(flat, 10), std::invalid_argument);
  core::Mesh bad = rectangle();
  bad.triangles.push_back({0, 1, 9});  // indexes past the vertices
  EXPECT_THROW((void)surface_samples(bad, 10), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::grasp
