// SPDX-License-Identifier: BSD-3-Clause
// Plane bounds (OBB, hull) and connected components against analytic rectangles.
#include <cmath>
#include <limits>
#include <numbers>

#include "support/test_support.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/planes/plane_bounds.h"

namespace wsm::planes {
namespace {

// Points on a regular grid (spacing 5 mm) filling a w × h rectangle centred at `centre` on the
// plane z = height, rotated by `yaw` about z.
void add_rectangle(core::Cloud& c, const Eigen::Vector3d& centre, double w, double h, double yaw) {
  const Eigen::Rotation2Dd r(yaw);
  for (double x = -w / 2; x <= w / 2 + 1e-9; x += 0.005) {
    for (double y = -h / 2; y <= h / 2 + 1e-9; y += 0.005) {
      const Eigen::Vector2d q = r * Eigen::Vector2d(x, y);
      c.positions.emplace_back(Eigen::Vector3d(centre.x() + q.x(), centre.y() + q.y(), centre.z()).cast<float>());
    }
  }
}

core::Cloud rectangles(const std::vector<std::tuple<Eigen::Vector3d, double, double, double>>& rs) {
  core::Cloud c;
  for (const auto& [centre, w, h, yaw] : rs) add_rectangle(c, centre, w, h, yaw);
  c.width = c.size();
  c.T_cloud_sensor.translation() = Eigen::Vector3d(0, 0, 5);  // the sensor looks down from above
  return c;
}

std::vector<std::uint32_t> all_indices(const core::Cloud& c) {
  std::vector<std::uint32_t> idx(c.size());
  for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
  return idx;
}

const core::Plane kTable = core::Plane::from_point_normal({0, 0, 0.7}, {0, 0, 1});

TEST(PlaneBounds, RotatedRectangleGivesItsBoxAndHull) {
  const double yaw = 0.4;
  const core::Cloud c = rectangles({{{1.0, -2.0, 0.7}, 1.2, 0.6, yaw}});
  const core::PlaneBounds b = plane_bounds(kTable, c, all_indices(c));
  // The grid starts at −w/2 and steps 5 mm: the last column may stop short of +w/2 by < 5 mm.
  EXPECT_NEAR(b.half_extents_m.x(), 0.6, 0.003);
  EXPECT_NEAR(b.half_extents_m.y(), 0.3, 0.003);
  const Eigen::Vector3d x_axis = b.T_frame_box.linear().col(0);
  EXPECT_NEAR(std::abs(x_axis.dot(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0))), 1.0, 1e-4);
  EXPECT_NEAR(b.T_frame_box.linear().col(2).dot(Eigen::Vector3d::UnitZ()), 1.0, 1e-9);
  EXPECT_LT((b.T_frame_box.translation() - Eigen::Vector3d(1.0, -2.0, 0.7)).norm(), 0.004);
  EXPECT_NEAR(b.area_m2, 1.2 * 0.6, 0.01);
  // Float rounding bends the grid's edges slightly, so the hull may keep a few points along
  // them: every vertex lies on the rectangle's border, and its four corners are vertices.
  ASSERT_GE(b.hull.size(), 4u);
  const Eigen::Rotation2Dd to_local(-yaw);
  auto local = [&](const Eigen::Vector3d& v) { return Eigen::Vector2d(to_local * Eigen::Vector2d(v.x() - 1.0, v.y() + 2.0)); };
  for (const auto& v : b.hull) {
    EXPECT_NEAR(v.z(), 0.7, 1e-6);
    const Eigen::Vector2d q = local(v);
    EXPECT_LT(std::min(0.6 - std::abs(q.x()), 0.3 - std::abs(q.y())), 0.004) << q.transpose();
  }
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0.6, 0.3), {-0.6, 0.3}, {-0.6, -0.3}, {0.6, -0.3}}) {
    double nearest = 1;
    for (const auto& v : b.hull) nearest = std::min(nearest, (local(v) - corner).norm());
    EXPECT_LT(nearest, 0.006) << corner.transpose();
  }
  // Counter-clockwise seen from +z (the normal's side).
  const Eigen::Vector3d e1 = b.hull[1] - b.hull[0], e2 = b.hull[2] - b.hull[1];
  EXPECT_GT(e1.cross(e2).z(), 0);
}

TEST(PlaneBounds, DegenerateInputsGiveZeroArea) {
  EXPECT_EQ(plane_bounds(kTable, std::span<const Eigen::Vector3d>{}).area_m2, 0);
  const std::vector<Eigen::Vector3d> line{{0, 0, 0.7}, {1, 0, 0.7}, {2, 0, 0.7}, {0.5, 0, 0.7}};
  const core::PlaneBounds b = plane_bounds(kTable, line);
  EXPECT_EQ(b.area_m2, 0);
  EXPECT_NEAR(b.half_extents_m.x(), 1.0, 1e-9);
  EXPECT_NEAR(b.half_extents_m.y(), 0.0, 1e-9);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Eigen::Vector3d> with_nan{{nan, 0, 0.7}, {0, 0, 0.7}, {1, 0, 0.7}, {0, 1, 0.7}};
  EXPECT_NEAR(plane_bounds(kTable, with_nan).area_m2, 0.5, 1e-12);
  core::Cloud c = core::Cloud::unorganized(3);
  EXPECT_THROW(static_cast<void>(plane_bounds(kTable, c, std::vector<std::uint32_t>{5})), std::out_of_range);
}

TEST(PlaneBounds, FarFromTheOriginKeepsMillimetres) {
  const Eigen::Vector3d centre(12000, 3000, 0.7);
  const core::Cloud c = rectangles({{centre, 0.8, 0.4, 0.0}});
  const core::Plane table = core::Plane::from_point_normal(centre, {0, 0, 1});
  const core::PlaneBounds b = plane_bounds(table, c, all_indices(c));
  // Float positions 12 km out are quantized to ~1 mm.
  EXPECT_NEAR(b.half_extents_m.x(), 0.4, 0.004);
  EXPECT_NEAR(b.half_extents_m.y(), 0.2, 0.004);
  EXPECT_LT((b.T_frame_box.translation() - centre).norm(), 0.004);
}

TEST(PlaneComponents, TwoTablesAtTheSameHeightAreTwoComponents) {
  // Two 1 × 0.6 m tables 20 cm apart, and a third touching the first (one component with it).
  const core::Cloud c = rectangles({{{0, 0, 0.7}, 1.0, 0.6, 0.0},
                                    {{1.2, 0, 0.7}, 1.0, 0.6, 0.0},
                                    {{0, 0.6, 0.7}, 1.0, 0.6, 0.0}});
  const PlaneComponents split = split_plane_components(kTable, c, all_indices(c), 0.03);
  ASSERT_EQ(split.components.size(), 2u);
  const std::size_t per_table = c.size() / 3;
  EXPECT_EQ(split.components[0].size(), 2 * per_table);
  EXPECT_EQ(split.components[1].size(), per_table);
  for (std::uint32_t i : split.components[1]) EXPECT_GT(c.positions[i].x(), 0.65f);
  EXPECT_THROW(static_cast<void>(split_plane_components(kTable, c, all_indices(c), 0.0)), std::invalid_argument);
  EXPECT_TRUE(split_plane_components(kTable, c, {}, 0.03).components.empty());
}

TEST(PlaneComponents, ATinyCellIsHeldAtOneNanometre) {
  const core::Cloud c = rectangles({{{0, 0, 0.7}, 0.0, 0.0, 0.0}, {{0, 0, 0.7}, 0.0, 0.0, 0.0}});  // coincident
  const PlaneComponents split = split_plane_components(kTable, c, all_indices(c), 1e-40);
  EXPECT_GE(split.cell_used_m, 1e-9);
  EXPECT_EQ(split.components.size(), 1u);
  EXPECT_THROW(static_cast<void>(split_plane_components(kTable, c, std::vector<std::uint32_t>{99}, 0.03)),
               std::out_of_range);
}

TEST(PlaneComponents, HugePlanesUseCoarserCells) {
  const core::Cloud c = rectangles({{{0, 0, 0.7}, 0.1, 0.1, 0.0}, {{5000, 5000, 0.7}, 0.1, 0.1, 0.0}});
  const PlaneComponents split = split_plane_components(kTable, c, all_indices(c), 0.01);
  EXPECT_GT(split.cell_used_m, 0.01);
  EXPECT_EQ(split.components.size(), 2u);
}

TEST(ExtractPlanes, TwoTablesAtTheSameHeightAreTwoBoundedPlanes) {
  const core::Cloud c = rectangles({{{-0.7, 0, 0.7}, 1.0, 0.6, 0.0}, {{0.7, 0, 0.7}, 1.0, 0.6, 0.2}});
  const PlaneExtraction r = extract_planes(c, {});
  ASSERT_EQ(r.status, core::StatusCode::ok);
  ASSERT_EQ(r.planes.size(), 2u);
  for (const ExtractedPlane& p : r.planes) {
    ASSERT_TRUE(p.plane.has_bounds);
    EXPECT_NEAR(p.plane.normal.z(), 1.0, 1e-6);  // towards the sensor above
    EXPECT_NEAR(p.plane.offset, -0.7, 1e-4);
    EXPECT_NEAR(p.plane.bounds.area_m2, 0.6, 0.015);
    EXPECT_EQ(p.inliers.size(), c.size() / 2);
  }
  EXPECT_NEAR(std::abs(r.planes[0].plane.bounds.T_frame_box.translation().x()), 0.7, 0.005);
  EXPECT_LT(r.planes[0].plane.bounds.T_frame_box.translation().x() *
                r.planes[1].plane.bounds.T_frame_box.translation().x(),
            0);
}

}  // namespace
}  // namespace wsm::planes
