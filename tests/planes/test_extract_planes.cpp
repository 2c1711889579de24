// SPDX-License-Identifier: BSD-3-Clause
// Plane extraction against analytic planes and the simulator's ground-truth table.
#include <cmath>
#include <limits>
#include <numbers>

#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/planes/normals.h"
#include "wsm/sim/random.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::planes {
namespace {

const core::PinholeCamera kCam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)) * 180 / std::numbers::pi;
}

// An organized cloud of a floor (y = 0.5 m below the camera, normal −y toward it) and a wall
// (z = 3 m, normal −z), each pixel on the nearer of the two, with Gaussian noise along the ray.
core::Cloud floor_and_wall(double noise_m, std::uint64_t seed) {
  sim::Random rng(seed);
  core::ImageF32 depth(640, 480, 1);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const double ry = (v - kCam.cy) / kCam.fy;  // ray (rx, ry, 1)
      double z = 3.0;                              // wall
      if (ry > 0) z = std::min(z, 0.5 / ry);       // floor: y = ry·z = 0.5
      depth.at(u, v) = static_cast<float>(z * (1 + rng.normal(0, noise_m) / z));
    }
  }
  return core::cloud_from_depth(depth, kCam);
}

const ExtractedPlane* closest(const PlaneExtraction& r, const Eigen::Vector3d& normal) {
  const ExtractedPlane* best = nullptr;
  for (const auto& p : r.planes) {
    if (!best || angle_deg(p.plane.normal, normal) < angle_deg(best->plane.normal, normal)) best = &p;
  }
  return best;
}

TEST(ExtractPlanes, FloorAndWallOfAnAnalyticScene) {
  const core::Cloud cloud = floor_and_wall(0.002, 1);
  const auto normals = organized_normals(cloud);
  const PlaneExtraction r = extract_planes(cloud, normals);
  ASSERT_EQ(r.status, core::StatusCode::ok);
  ASSERT_GE(r.planes.size(), 2u);
  const ExtractedPlane* floor = closest(r, {0, -1, 0});
  const ExtractedPlane* wall = closest(r, {0, 0, -1});
  ASSERT_TRUE(floor && wall && floor != wall);
  EXPECT_LT(angle_deg(floor->plane.normal, {0, -1, 0}), 0.5);
  EXPECT_LT(angle_deg(wall->plane.normal, {0, 0, -1}), 0.5);
  // Normals face the camera: floor n = (0, −1, 0), d = 0.5; wall n = (0, 0, −1), d = 3.
  EXPECT_NEAR(floor->plane.offset, 0.5, 0.003);
  EXPECT_NEAR(wall->plane.offset, 3.0, 0.003);
  // The floor is nearer than the wall below row cy + fy/6 = 327: rows 328-479, 97280 pixels;
  // the wall has the other 209920. Points at the crease may go to either plane.
  EXPECT_GT(floor->inliers.size(), 0.98 * 97280);
  EXPECT_GT(wall->inliers.size(), 0.98 * 209920);
}

TEST(ExtractPlanes, SameSeedSamePlanes) {
  const core::Cloud cloud = floor_and_wall(0.003, 2);
  const PlaneExtraction a = extract_planes(cloud, {}, {.seed = 5});
  const PlaneExtraction b = extract_planes(cloud, {}, {.seed = 5});
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    EXPECT_EQ(a.planes[i].plane.normal, b.planes[i].plane.normal);
    EXPECT_EQ(a.planes[i].inliers, b.planes[i].inliers);
  }
}

TEST(ExtractPlanes, PlanesTwelveKilometresAwayKeepTheirPrecision) {
  // Shift the scene 12 km along x (a georeferenced cloud): float positions there are quantized
  // to ~1 mm, and the fit must not lose more than that (PCL issue #3041).
  core::Cloud cloud = floor_and_wall(0.002, 3);
  const Eigen::Vector3f shift(12000.f, 0.f, 0.f);
  for (auto& p : cloud.positions) p += shift;
  cloud.T_cloud_sensor.translation() = shift.cast<double>();
  const PlaneExtraction r = extract_planes(cloud, {});
  ASSERT_GE(r.planes.size(), 2u);
  const ExtractedPlane* floor = closest(r, {0, -1, 0});
  EXPECT_LT(angle_deg(floor->plane.normal, {0, -1, 0}), 0.5);
  // The offset d is the distance from the world origin, 12 km away: a normal error of 1e-6 rad
  // moves it by 12 mm, so precision is judged where the data are: true floor points under the
  // camera lie on the fitted plane within 3 mm.
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(12000, 0.5, 1.0), Eigen::Vector3d(12000.5, 0.5, 2.5),
                                  Eigen::Vector3d(11999.5, 0.5, 1.5)}) {
    EXPECT_NEAR(floor->plane.signed_distance(p), 0, 0.003) << p.transpose();
  }
}

TEST(FitPlane, ExactPlaneFarFromTheOrigin) {
  // Points on z = 0.1·(x − 12000) + 2, spread 1 m around x = 12 km: the fit recovers the normal
  // (−0.1, 0, 1)/|·| and passes through the points to well within float quantization (~1 mm).
  core::Cloud c = core::Cloud::unorganized(400);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double x = 12000 + 0.05 * static_cast<double>(i % 20), y = 0.05 * static_cast<double>(i / 20);
    c.positions[i] = Eigen::Vector3d(x, y, 0.1 * (x - 12000) + 2).cast<float>();
  }
  std::vector<std::uint32_t> all(c.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  const PlaneFit f = fit_plane(c, all);
  ASSERT_EQ(f.status, core::StatusCode::ok);
  EXPECT_LT(angle_deg(f.plane.normal, {-0.1, 0, 1}), 0.05);
  EXPECT_NEAR(f.plane.signed_distance({12000.5, 0.5, 2.05}), 0, 2e-3);
  EXPECT_LT(f.rmse_m, 1e-3);
}

TEST(ExtractPlanes, BadAndDegenerateInputs) {
  EXPECT_EQ(extract_planes(core::Cloud{}, {}).status, core::StatusCode::too_few_points);
  core::Cloud two = core::Cloud::unorganized(2);
  EXPECT_EQ(extract_planes(two, {}).status, core::StatusCode::too_few_points);
  core::Cloud line = core::Cloud::unorganized(5000);
  for (std::size_t i = 0; i < line.size(); ++i) line.positions[i] = {0.001f * static_cast<float>(i), 0, 1};
  EXPECT_EQ(extract_planes(line, {}).status, core::StatusCode::not_found);
  EXPECT_EQ(fit_plane(line, std::vector<std::uint32_t>{0, 1, 2, 3}).status, core::StatusCode::too_few_points);
  core::Cloud nan = floor_and_wall(0.002, 4);
  for (std::size_t i = 0; i < nan.size(); i += 3) nan.positions[i].x() = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 1; i < nan.size(); i += 7) nan.positions[i].z() = std::numeric_limits<float>::infinity();
  EXPECT_EQ(extract_planes(nan, {}).status, core::StatusCode::ok);
  EXPECT_THROW(extract_planes(nan, {}, {.inlier_threshold_m = -1}), std::invalid_argument);
  std::vector<Eigen::Vector3f> short_normals(10);
  EXPECT_THROW_WITH(extract_planes(nan, short_normals), std::invalid_argument, "normals has 10 entries");
  EXPECT_THROW(organized_normals(line), std::invalid_argument);
}

TEST(OrganizedNormals, FaceTheCameraAndMatchThePlanes) {
  const core::Cloud cloud = floor_and_wall(0.0, 1);
  const auto n = organized_normals(cloud, {.step_px = 1});
  // Wall pixel near the top, floor pixel near the bottom.
  EXPECT_LT(angle_deg(n[cloud.index(320, 50)].cast<double>(), {0, 0, -1}), 0.1);
  EXPECT_LT(n[cloud.index(320, 50)].z(), 0);
  EXPECT_LT(angle_deg(n[cloud.index(320, 470)].cast<double>(), {0, -1, 0}), 0.1);
  EXPECT_LT(n[cloud.index(320, 470)].y(), 0);
}

TEST(ExtractPlanesSim, TableTopOfANoisySyntheticScene) {
  // Accuracy goal of the planes issue: table normal < 0.5 degrees, offset < 3 mm, RGB-D noise on.
  const sim::Scene s = sim::generate_scene({.seed = 2});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, s);
  sim::Random rng(2);
  const Eigen::Vector3d t = s.target().T_world_object.translation();
  const core::Pose T_world_camera = sim::views_around(t, 1, 0.9, 0.9, 0, t - Eigen::Vector3d(0, 1, 0)).front();
  const sim::SensorFrame f = sim::simulate_view(sr, kCam, T_world_camera, {}, rng);
  const core::Cloud cloud = core::cloud_from_depth(f.depth, kCam);
  const PlaneExtraction r = extract_planes(cloud, organized_normals(cloud));
  ASSERT_EQ(r.status, core::StatusCode::ok);
  // The ground-truth table plane in the camera frame: n_c = Rᵀ n_w, d_c = d_w + n_w · t.
  const Eigen::Vector3d n_c = T_world_camera.linear().transpose() * s.table_plane.normal;
  const double d_c = s.table_plane.offset + s.table_plane.normal.dot(T_world_camera.translation());
  // The table and the floor are parallel: the one nearest in offset among those within 2°.
  const ExtractedPlane* table = nullptr;
  for (const auto& p : r.planes) {
    if (angle_deg(p.plane.normal, n_c) < 2 &&
        (!table || std::abs(p.plane.offset - d_c) < std::abs(table->plane.offset - d_c))) {
      table = &p;
    }
  }
  ASSERT_TRUE(table);
  EXPECT_LT(angle_deg(table->plane.normal, n_c), 0.5);
  EXPECT_NEAR(table->plane.offset, d_c, 0.003);
}

TEST(ExtractPlanesSim, FloorAndWallOfAWideNoisyView) {
  const sim::Scene s = sim::generate_scene({.seed = 3});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, s);
  sim::Random rng(3);
  const core::Pose T_world_camera = sim::look_at({0.3, -2.4, 1.7}, {0.0, 0.6, 0.5});
  const sim::SensorFrame f = sim::simulate_view(sr, kCam, T_world_camera, {}, rng);  // RGB-D noise on
  const core::Cloud cloud = core::transformed(core::cloud_from_depth(f.depth, kCam), T_world_camera);
  const PlaneExtraction r = extract_planes(cloud, {});
  ASSERT_EQ(r.status, core::StatusCode::ok);
  // The table 2.6 m away is left to the close-up test: there the simulated sensor's disparity
  // steps (centimetres at that range) slice it into strips thicker than τ = 1 cm.
  for (const core::Plane* truth : {&s.floor_plane, &s.wall_plane}) {
    const ExtractedPlane* found = nullptr;
    for (const auto& p : r.planes) {
      if (angle_deg(p.plane.normal, truth->normal) < 2 && p.plane.normal.dot(truth->normal) > 0 &&
          std::abs(p.plane.offset - truth->offset) < 0.03) {
        found = &p;
      }
    }
    ASSERT_TRUE(found) << "plane " << truth->normal.transpose() << " d " << truth->offset << " not found";
    // Noise grows with range: the wall is 3.9 m away, where the simulated sensor's σ (about
    // 2.4 cm, plus 4 cm disparity steps) exceeds τ = 1 cm, so its inliers are a truncated slab
    // and the fit stays near the RANSAC candidate: degrees and centimetres there, not the
    // close-up table's half degree and 3 mm (a fixed τ, as PCL and Open3D use).
    EXPECT_LT(angle_deg(found->plane.normal, truth->normal), 2.0);
    EXPECT_NEAR(found->plane.offset, truth->offset, 0.04);
    EXPECT_TRUE(found->plane.has_bounds);
    EXPECT_GT(found->plane.bounds.area_m2, 0.2);
  }
}

TEST(ExtractPlanes, KeypointsDriveStageOne) {
  // Keypoints on the floor only: stage 1 can propose the floor and nothing else, so the wall
  // (twice the floor's points) is not found; with keypoints on both, both are.
  const core::Cloud cloud = floor_and_wall(0.002, 8);
  std::vector<std::uint32_t> floor_keys, all_keys;
  for (std::uint32_t i = 0; i < cloud.size(); i += 97) {
    all_keys.push_back(i);
    if (i / cloud.width > 340) floor_keys.push_back(i);  // rows below the crease at 327
  }
  const PlaneExtraction only_floor = extract_planes(cloud, {}, {}, floor_keys);
  ASSERT_EQ(only_floor.planes.size(), 1u);
  EXPECT_LT(angle_deg(only_floor.planes[0].plane.normal, {0, -1, 0}), 0.5);
  const PlaneExtraction both = extract_planes(cloud, {}, {}, all_keys);
  ASSERT_EQ(both.planes.size(), 2u);
  EXPECT_THROW(static_cast<void>(extract_planes(cloud, {}, {}, std::vector<std::uint32_t>{1u << 30})),
               std::invalid_argument);
}

TEST(ExtractPlanes, TwoEquallyGoodPlanesAreBothFoundTheSameWayEveryTime) {
  // Two parallel 1 × 1 m planes of the same 40 000 points, 30 cm apart, seen from above.
  core::Cloud c = core::Cloud::unorganized(0);
  for (double z : {0.0, 0.3}) {
    for (int i = 0; i < 200; ++i) {
      for (int j = 0; j < 200; ++j) c.positions.emplace_back(0.005f * static_cast<float>(i), 0.005f * static_cast<float>(j), static_cast<float>(z));
    }
  }
  c.width = c.size();
  c.T_cloud_sensor.translation() = Eigen::Vector3d(0.5, 0.5, 3);
  const PlaneExtraction a = extract_planes(c, {});
  const PlaneExtraction b = extract_planes(c, {});
  ASSERT_EQ(a.status, core::StatusCode::ok);
  ASSERT_EQ(a.planes.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a.planes[k].inliers.size(), 40000u);
    EXPECT_NEAR(std::abs(a.planes[k].plane.normal.z()), 1.0, 1e-9);
    EXPECT_EQ(a.planes[k].inliers, b.planes[k].inliers);
  }
  EXPECT_NEAR(std::abs(a.planes[0].plane.offset - a.planes[1].plane.offset), 0.3, 1e-5);
}

TEST(ExtractPlanes, AFloorAmongManyFarOutliersIsFoundForEverySeed) {
  // 40 000 points of a 4 x 4 m floor among 60 000 outliers spread over a 200 m cube: early
  // candidates have a support ratio so small that the adaptive bound's estimate exceeds the
  // range of int (it once wrapped and ended stage 1 at once).
  sim::Random rng(11);
  core::Cloud c = core::Cloud::unorganized(0);
  for (int i = 0; i < 40000; ++i) {
    c.positions.emplace_back(static_cast<float>(rng.uniform(-2, 2)), static_cast<float>(rng.uniform(-2, 2)), 0.f);
  }
  for (int i = 0; i < 60000; ++i) {
    c.positions.emplace_back(static_cast<float>(rng.uniform(-100, 100)), static_cast<float>(rng.uniform(-100, 100)),
                             static_cast<float>(rng.uniform(-100, 100)));
  }
  c.width = c.size();
  c.T_cloud_sensor.translation() = Eigen::Vector3d(0, 0, 3);
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const PlaneExtraction r = extract_planes(c, {}, {.max_planes = 1, .seed = seed});
    ASSERT_EQ(r.planes.size(), 1u) << "seed " << seed;
    EXPECT_NEAR(std::abs(r.planes[0].plane.normal.z()), 1.0, 1e-3) << "seed " << seed;
  }
  // "Unlimited" plane counts are accepted.
  EXPECT_EQ(extract_planes(c, {}, {.max_planes = std::numeric_limits<int>::max()}).status, core::StatusCode::ok);
}

TEST(ExtractPlanes, APlaneInAFewImageRowsIsFound) {
  // Clutter everywhere but rows 64-100, which see a wall 2 m away: the refit's interleaved
  // sample must still reach it (a sample of whole row bands once missed it).
  sim::Random rng(12);
  core::ImageF32 depth(640, 480, 1);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) depth.at(u, v) = v >= 64 && v <= 100 ? 2.0f : static_cast<float>(rng.uniform(0.5, 6.0));
  }
  const core::Cloud cloud = core::cloud_from_depth(depth, kCam);
  const PlaneExtraction r = extract_planes(cloud, {});
  ASSERT_EQ(r.status, core::StatusCode::ok);
  const ExtractedPlane* wall = closest(r, {0, 0, -1});
  ASSERT_TRUE(wall);
  EXPECT_LT(angle_deg(wall->plane.normal, {0, 0, -1}), 0.5);
  EXPECT_NEAR(wall->plane.offset, 2.0, 0.003);
  EXPECT_GT(wall->inliers.size(), 0.95 * 37 * 640);
}

TEST(ExtractPlanes, AParallelTwinOfANoisyPlaneJoinsIt) {
  // A 2 x 2 m floor, and 5000 of its points measured 1.3 cm high (beyond τ = 1 cm) over the
  // middle of it, as a noisy carpet gives: one plane with all the points, not two.
  core::Cloud c = core::Cloud::unorganized(0);
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) c.positions.emplace_back(0.01f * static_cast<float>(i) - 1, 0.01f * static_cast<float>(j) - 1, 0.f);
  }
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 50; ++j) c.positions.emplace_back(0.01f * static_cast<float>(i) - 0.5f, 0.02f * static_cast<float>(j) - 0.5f, 0.013f);
  }
  c.width = c.size();
  c.T_cloud_sensor.translation() = Eigen::Vector3d(0, 0, 2);
  const PlaneExtraction r = extract_planes(c, {});
  ASSERT_EQ(r.planes.size(), 1u);
  EXPECT_EQ(r.planes[0].inliers.size(), c.size());
  EXPECT_NEAR(r.planes[0].plane.offset, 0.0, 1e-3);
}

TEST(KnnNormals, MatchTheAnalyticPlanesOfAnUnorganizedCloud) {
  core::Cloud organized = floor_and_wall(0.0, 1);
  core::Cloud cloud = core::Cloud::unorganized(0);
  for (const auto& p : organized.positions) {
    if (p.allFinite()) cloud.positions.push_back(p);
  }
  cloud.positions.push_back(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  cloud.width = cloud.size();
  const auto n = knn_normals(cloud, {.k = 12, .max_radius_m = 0.1});
  ASSERT_EQ(n.size(), cloud.size());
  EXPECT_FALSE(n.back().allFinite());
  // Points well inside the wall (z = 3) and the floor (y = 0.5), away from the crease.
  std::size_t wall = 0, floor = 0;
  for (std::size_t i = 0; i + 1 < cloud.size(); i += 97) {
    const Eigen::Vector3f& p = cloud.positions[i];
    if (std::abs(p.z() - 3.0f) < 1e-4f && p.y() < 0.4f) {
      EXPECT_LT(angle_deg(n[i].cast<double>(), {0, 0, -1}), 0.5) << p.transpose();
      EXPECT_LT(n[i].z(), 0);
      ++wall;
    } else if (std::abs(p.y() - 0.5f) < 1e-4f && p.z() < 2.8f) {
      EXPECT_LT(angle_deg(n[i].cast<double>(), {0, -1, 0}), 0.5) << p.transpose();
      EXPECT_LT(n[i].y(), 0);
      ++floor;
    }
  }
  EXPECT_GT(wall, 100u);
  EXPECT_GT(floor, 100u);
  EXPECT_THROW(static_cast<void>(knn_normals(cloud, {.k = 2})), std::invalid_argument);
  const core::Cloud two = core::Cloud::unorganized(2);
  EXPECT_FALSE(knn_normals(two)[0].allFinite());
}

TEST(Normals, TheSameAtOneAndTwoThreads) {
  const core::Cloud cloud = floor_and_wall(0.003, 6);
  EXPECT_EQ(organized_normals(cloud, {.threads = 1}), organized_normals(cloud, {.threads = 2}));
  core::Cloud sub = core::Cloud::unorganized(0);
  for (std::size_t i = 0; i < cloud.size(); i += 13) sub.positions.push_back(cloud.positions[i]);
  sub.width = sub.size();
  const auto a = knn_normals(sub, {.threads = 1}), b = knn_normals(sub, {.threads = 2});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].allFinite() || b[i].allFinite()) {
      ASSERT_EQ(a[i], b[i]) << i;
    }
  }
}

TEST(ExtractPlanes, TheSamePlanesAtOneAndTwoThreads) {
  const core::Cloud cloud = floor_and_wall(0.003, 7);
  const PlaneExtraction a = extract_planes(cloud, {}, {.seed = 9, .threads = 1});
  const PlaneExtraction b = extract_planes(cloud, {}, {.seed = 9, .threads = 2});
  ASSERT_EQ(a.planes.size(), b.planes.size());
  ASSERT_GE(a.planes.size(), 2u);
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    EXPECT_EQ(a.planes[i].plane.normal, b.planes[i].plane.normal);
    EXPECT_EQ(a.planes[i].plane.offset, b.planes[i].plane.offset);
    EXPECT_EQ(a.planes[i].inliers, b.planes[i].inliers);
  }
}

}  // namespace
}  // namespace wsm::planes
