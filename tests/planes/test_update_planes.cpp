// SPDX-License-Identifier: BSD-3-Clause
// Incremental plane update over registered views of a simulated scene, against its ground truth.
#include <cmath>
#include <numbers>

#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/planes/update_planes.h"
#include "wsm/sim/random.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::planes {
namespace {

const core::PinholeCamera kCam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)) * 180 / std::numbers::pi;
}

TEST(PlaneStatistics, MergedEqualsTheStatisticsOfTheUnion) {
  core::Cloud c = core::Cloud::unorganized(300);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double x = 12000 + 0.01 * static_cast<double>(i % 17), y = 0.013 * static_cast<double>(i % 23);
    c.positions[i] = Eigen::Vector3d(x, y, 0.2 * (x - 12000) + 0.001 * static_cast<double>(i % 3)).cast<float>();
  }
  std::vector<std::uint32_t> a, b, all;
  for (std::uint32_t i = 0; i < c.size(); ++i) (i < 120 ? a : b).push_back(i), all.push_back(i);
  PlaneStatistics merged = PlaneStatistics::of(c, a);
  merged.merge(PlaneStatistics::of(c, b));
  const PlaneStatistics whole = PlaneStatistics::of(c, all);
  EXPECT_EQ(merged.count, whole.count);
  EXPECT_LT((merged.mean - whole.mean).norm(), 1e-9);
  EXPECT_LT((merged.scatter - whole.scatter).norm(), 1e-9 * whole.scatter.norm());
  core::Plane p;
  double rmse = 0;
  EXPECT_TRUE(merged.fit({12000, 0, 10}, p, rmse));
  EXPECT_LT(angle_deg(p.normal, {-0.2, 0, 1}), 0.2);
  EXPECT_FALSE(PlaneStatistics{}.fit({0, 0, 0}, p, rmse));
}

// The view's cloud in the world frame (the views are registered by their ground-truth poses).
core::Cloud world_cloud(const sim::SensorFrame& f) {
  return core::transformed(core::cloud_from_depth(f.depth, kCam), f.T_world_camera);
}

TEST(UpdatePlanes, ASecondViewRefinesTheTableAndExtendsItsBounds) {
  const sim::Scene s = sim::generate_scene({.seed = 4});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, s);
  sim::Random rng(4);
  const Eigen::Vector3d t = s.target().T_world_object.translation();
  // Two close views from either side: each sees part of the table.
  const auto poses = sim::views_around(t, 2, 0.6, 1.0, 1.8, t - Eigen::Vector3d(0, 1, 0));
  const core::Cloud v0 = world_cloud(sim::simulate_view(sr, kCam, poses[0], {}, rng));
  const core::Cloud v1 = world_cloud(sim::simulate_view(sr, kCam, poses[1], {}, rng));

  const PlaneExtraction first = extract_planes(v0, {});
  ASSERT_EQ(first.status, core::StatusCode::ok);
  std::vector<TrackedPlane> tracked;
  for (const ExtractedPlane& e : first.planes) tracked.push_back(track_plane(v0, e, 0));
  auto table_of = [&](const std::vector<TrackedPlane>& ps) {
    const TrackedPlane* best = nullptr;
    for (const auto& p : ps) {
      if (angle_deg(p.plane.normal, s.table_plane.normal) < 2 && std::abs(p.plane.offset - s.table_plane.offset) < 0.02 &&
          (!best || p.statistics.count > best->statistics.count)) {
        best = &p;
      }
    }
    return best;
  };
  const TrackedPlane* before = table_of(tracked);
  ASSERT_TRUE(before);
  const double area_before = before->plane.bounds.area_m2;
  const double count_before = before->statistics.count;

  const PlaneUpdate u = update_planes(tracked, v1, {}, {.view = 1});
  ASSERT_EQ(u.status, core::StatusCode::ok);
  ASSERT_EQ(u.inliers.size(), u.planes.size());
  EXPECT_GE(u.refined, 1u);
  const TrackedPlane* after = table_of(u.planes);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->views, 2);
  EXPECT_EQ(after->last_view, 1);
  const std::size_t k = static_cast<std::size_t>(after - u.planes.data());
  EXPECT_EQ(after->statistics.count, count_before + static_cast<double>(u.inliers[k].size()));
  // Accuracy against the ground-truth table (RGB-D noise on) and bounds inside the real table.
  EXPECT_LT(angle_deg(after->plane.normal, s.table_plane.normal), 0.5);
  EXPECT_NEAR(after->plane.offset, s.table_plane.offset, 0.003);
  EXPECT_GT(after->plane.bounds.area_m2, 1.1 * area_before);
  EXPECT_LT(after->plane.bounds.area_m2, s.table_size_m.prod() + 0.02);
  for (const Eigen::Vector3d& v : after->plane.bounds.hull) {
    EXPECT_LT(std::abs(v.x()), s.table_size_m.x() / 2 + 0.02) << v.transpose();
    EXPECT_LT(std::abs(v.y()), s.table_size_m.y() / 2 + 0.02) << v.transpose();
  }
  // No point is claimed twice.
  std::vector<int> owner(v1.size(), 0);
  for (const auto& in : u.inliers) {
    for (std::uint32_t i : in) ASSERT_EQ(owner[i]++, 0) << i;
  }
}

TEST(UpdatePlanes, BadInputs) {
  std::vector<TrackedPlane> none;
  const core::Cloud empty;
  EXPECT_EQ(update_planes(none, empty, {}).status, core::StatusCode::too_few_points);
  core::Cloud c = core::Cloud::unorganized(10);
  std::vector<Eigen::Vector3f> normals(3);
  EXPECT_THROW_WITH(static_cast<void>(update_planes(none, c, normals)), std::invalid_argument, "normals has 3");
  EXPECT_THROW(static_cast<void>(update_planes(none, c, {}, {.attach_distance_m = -1})), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::planes
