// SPDX-License-Identifier: BSD-3-Clause
// Table selection, object clusters and search-space reduction against the simulator's ground
// truth, the PCL table scenes (milk.pcd is the carton's ground-truth segmentation) and analytic
// cases.
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/pcd.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/planes/plane_bounds.h"
#include "wsm/segment/search_space.h"
#include "wsm/segment/table_region.h"
#include "wsm/segment/table_scene.h"
#include "wsm/sim/random.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::segment {
namespace {

const core::PinholeCamera kCam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

// A bounded horizontal table z = 0.7, 1.0 × 0.6 m centred at the origin, seen from above.
core::Plane unit_table() {
  core::Plane t = core::Plane::from_point_normal({0, 0, 0.7}, {0, 0, 1});
  std::vector<Eigen::Vector3d> corners{{-0.5, -0.3, 0.7}, {0.5, -0.3, 0.7}, {0.5, 0.3, 0.7}, {-0.5, 0.3, 0.7}};
  t.bounds = planes::plane_bounds(t, corners);
  t.has_bounds = true;
  return t;
}

TEST(TableRegion, HeightAndPolygon) {
  const TableRegion r(unit_table(), 0.01, 0.3, 0.05);
  EXPECT_TRUE(r.contains({0, 0, 0.8}));
  EXPECT_TRUE(r.contains({0.54, 0.0, 0.8}));   // within the 5 cm margin
  EXPECT_FALSE(r.contains({0.56, 0.0, 0.8}));  // beyond it
  EXPECT_FALSE(r.contains({0, 0, 0.705}));     // on the table
  EXPECT_FALSE(r.contains({0, 0, 1.01}));      // above the height limit
  EXPECT_FALSE(r.contains({0, 0, 0.6}));       // under the table
  core::Plane unbounded = core::Plane::from_point_normal({0, 0, 0.7}, {0, 0, 1});
  EXPECT_THROW(TableRegion(unbounded, 0, 1), std::invalid_argument);
  EXPECT_THROW(TableRegion(unit_table(), 0.5, 0.1), std::invalid_argument);
}

TEST(SearchSpace, KeepsKeypointsWithinTheObjectHeightAboveATable) {
  const std::vector<core::Plane> tables{unit_table()};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> keypoints{{0, 0, 0.75f},  {0.2f, 0.1f, 0.7f}, {0, 0, 1.2f},
                                               {2, 0, 0.75f},  {0, 0, 0.5f},       {nan, 0, 0.75f},
                                               {0.52f, 0, 0.8f}};
  const SearchSpace s = reduce_search_space(keypoints, tables, {.max_height_m = 0.3});
  EXPECT_EQ(s.total, 7u);
  EXPECT_EQ(s.kept, (std::vector<std::uint32_t>{0, 1, 6}));
  EXPECT_TRUE(reduce_search_space(keypoints, {}, {}).kept.empty());
  EXPECT_THROW(static_cast<void>(reduce_search_space(keypoints, tables, {.max_height_m = -1})), std::invalid_argument);
}

planes::ExtractedPlane fake_plane(const Eigen::Vector3d& normal, double d, std::size_t inliers, double area) {
  planes::ExtractedPlane e;
  e.plane.normal = normal.normalized();
  e.plane.offset = d;
  e.inliers.resize(inliers);
  e.plane.has_bounds = true;
  e.plane.bounds.area_m2 = area;
  return e;
}

TEST(SelectTable, TheNearestWellSupportedHorizontalPlane) {
  // Sensor at z = 1.6 m looking down: floor z = 0, table z = 0.74, a box top z = 0.9.
  const Eigen::Vector3d sensor(0, 0, 1.6);
  const std::vector<planes::ExtractedPlane> ps{fake_plane({1, 0, 0}, 1.0, 90000, 3.0),   // a wall
                                               fake_plane({0, 0, 1}, 0.0, 80000, 4.0),   // the floor
                                               fake_plane({0, 0, 1}, -0.74, 20000, 0.9), // the table
                                               fake_plane({0, 0, 1}, -0.9, 3000, 0.06),  // a box top
                                               fake_plane({0, 0, -1}, 2.5, 50000, 2.0)}; // a ceiling
  const TableChoice c = select_table(ps, sensor, {.up = Eigen::Vector3d::UnitZ()});
  EXPECT_EQ(c.status, core::StatusCode::ok);
  EXPECT_EQ(c.index, 2);  // nearer than the floor, larger than the box top
  // A floor alone is the support.
  const std::vector<planes::ExtractedPlane> floor_only{ps[0], ps[1]};
  EXPECT_EQ(select_table(floor_only, sensor, {.up = Eigen::Vector3d::UnitZ()}).index, 1);
  // A table too small against the floor (under 5 % of its score) loses to it.
  const std::vector<planes::ExtractedPlane> tiny_table{ps[1], fake_plane({0, 0, 1}, -0.74, 1500, 0.12)};
  EXPECT_EQ(select_table(tiny_table, sensor, {.up = Eigen::Vector3d::UnitZ()}).index, 0);
  // Up assumed from an upright camera (−y): the +z planes are walls then.
  EXPECT_EQ(select_table(ps, sensor).index, -1);
  EXPECT_EQ(select_table({}, sensor).status, core::StatusCode::not_found);
}

TEST(SegmentTableScene, NoTableAndBadInputs) {
  const core::Cloud empty;
  EXPECT_EQ(segment_table_scene(empty, {}).status, core::StatusCode::not_found);
  core::Cloud broken = core::Cloud::unorganized(3);
  broken.colors.resize(1);
  EXPECT_THROW(static_cast<void>(segment_table_scene(broken, {})), std::invalid_argument);
}

// --- Simulated scenes: each known object on the table is its own cluster -------------------

TEST(SegmentTableScene, EachObjectOnASimulatedTableIsItsOwnCluster) {
  // Objects at least 4 cm apart: closer than the clustering tolerance (2.5 cm) two objects are
  // one cluster by definition.
  const sim::Scene s = sim::generate_scene({.seed = 5, .gap_m = 0.04});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, s);
  sim::Random rng(5);
  const core::Pose T_world_camera = sim::look_at({0.0, -0.75, 1.55}, {0.0, 0.0, s.table_height_m});
  const sim::SensorFrame f = sim::simulate_view(sr, kCam, T_world_camera, {}, rng);  // RGB-D noise on
  const core::Cloud cloud = core::transformed(core::cloud_from_depth(f.depth, kCam), T_world_camera);
  const planes::PlaneExtraction planes = planes::extract_planes(cloud, {});
  const TableScene scene = segment_table_scene(cloud, planes.planes, {.table = {.up = Eigen::Vector3d::UnitZ()}});
  ASSERT_EQ(scene.status, core::StatusCode::ok);
  const core::Plane& table = planes.planes[static_cast<std::size_t>(scene.table.index)].plane;
  EXPECT_LT(std::acos(std::min(1.0, table.normal.dot(s.table_plane.normal))) * 180 / std::numbers::pi, 0.5);
  EXPECT_NEAR(table.offset, s.table_plane.offset, 0.003);

  std::map<std::uint32_t, std::size_t> cluster_of_point;
  for (std::size_t k = 0; k < scene.clusters.size(); ++k) {
    for (std::uint32_t i : scene.clusters[k].indices) cluster_of_point[i] = k;
  }
  std::set<std::size_t> used;
  int checked = 0;
  for (const sim::SceneObject& o : s.objects) {
    // The object's measured pixels above the table's 1 cm band (that band is the table's).
    std::vector<std::uint32_t> pixels;
    for (std::uint32_t i = 0; i < cloud.size(); ++i) {
      if (f.labels.data[i] == o.label() && cloud.positions[i].allFinite() &&
          s.table_plane.signed_distance(cloud.positions[i].cast<double>()) > 0.012) {
        pixels.push_back(i);
      }
    }
    if (pixels.size() < 300) continue;  // hidden or nearly so from this view
    std::map<std::size_t, std::size_t> hits;
    for (std::uint32_t i : pixels) {
      if (auto it = cluster_of_point.find(i); it != cluster_of_point.end()) ++hits[it->second];
    }
    ASSERT_FALSE(hits.empty()) << o.model << " is in no cluster";
    const auto best = std::max_element(hits.begin(), hits.end(), [](auto& a, auto& b) { return a.second < b.second; });
    const ObjectCluster& c = scene.clusters[best->first];
    const double recall = static_cast<double>(best->second) / static_cast<double>(pixels.size());
    const double precision = static_cast<double>(best->second) / static_cast<double>(c.indices.size());
    EXPECT_GE(recall, 0.9) << o.model;
    EXPECT_GE(precision, 0.9) << o.model;
    EXPECT_TRUE(used.insert(best->first).second) << o.model << " shares its cluster";
    EXPECT_FALSE(c.roi.empty());
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

// --- The PCL table scenes -------------------------------------------------------------------

TEST(SegmentTableScene, MugSceneTableAndOneMugCluster) {
  WSM_REQUIRE_DATA(path, "pcl_table_scenes/table_scene_mug_stereo_textured.pcd");
  const core::Cloud cloud = io::read_pcd(path);
  const planes::PlaneExtraction planes = planes::extract_planes(cloud, {});
  const TableScene scene = segment_table_scene(cloud, planes.planes);
  ASSERT_EQ(scene.status, core::StatusCode::ok);
  // The table is the largest horizontal plane; the other large one is the wall behind.
  const planes::ExtractedPlane& table = planes.planes[static_cast<std::size_t>(scene.table.index)];
  EXPECT_GT(table.inliers.size(), 100000u);
  EXPECT_GT(table.plane.normal.dot(Eigen::Vector3d(0, -1, 0)), std::cos(45 * std::numbers::pi / 180));
  // One mug-sized cluster (a mug is about 8 cm wide and 10 cm tall); anything else is a few
  // hundred points of stereo streaks at its silhouette.
  ASSERT_FALSE(scene.clusters.empty());
  const ObjectCluster& mug = scene.clusters.front();
  EXPECT_GT(mug.indices.size(), 10000u);
  EXPECT_NEAR(mug.height_m, 0.105, 0.02);
  EXPECT_GT(mug.obb.half_extents_m.head<2>().maxCoeff(), 0.035);
  EXPECT_LT(mug.obb.half_extents_m.head<2>().maxCoeff(), 0.08);
  for (std::size_t k = 1; k < scene.clusters.size(); ++k) EXPECT_LT(scene.clusters[k].indices.size(), 1000u);
  EXPECT_FALSE(mug.roi.empty());
}

TEST(SegmentTableScene, MilkSceneFloorSupportAndThreeObjects) {
  WSM_REQUIRE_DATA(path, "pcl_table_scenes/milk_cartoon_all_small_clorox.pcd");
  WSM_REQUIRE_DATA(milk_path, "pcl_table_scenes/milk.pcd");
  const core::Cloud cloud = io::read_pcd(path);
  const core::Cloud milk = io::read_pcd(milk_path);
  const planes::PlaneExtraction planes = planes::extract_planes(cloud, {});
  const TableScene scene = segment_table_scene(cloud, planes.planes);
  ASSERT_EQ(scene.status, core::StatusCode::ok);
  const planes::ExtractedPlane& floor = planes.planes[static_cast<std::size_t>(scene.table.index)];
  EXPECT_GT(floor.plane.bounds.area_m2, 1.0);  // the carpeted floor, metres across
  ASSERT_GE(scene.clusters.size(), 3u);
  // The three objects are the three largest clusters, tens of centimetres apart.
  for (std::size_t k = 0; k < 3; ++k) EXPECT_GT(scene.clusters[k].indices.size(), 5000u);
  // The rest are things on the floor 1.5-2 m away (chair bases), far smaller.
  if (scene.clusters.size() > 3) {
    EXPECT_LT(2 * scene.clusters[3].indices.size(), scene.clusters[2].indices.size());
  }
  for (std::size_t a = 0; a < 3; ++a) {
    for (std::size_t b = a + 1; b < 3; ++b) {
      EXPECT_GT((scene.clusters[a].centroid - scene.clusters[b].centroid).norm(), 0.15);
    }
  }
  // Ground truth: milk.pcd's points are scene points (identity pose); IoU with a cluster.
  std::set<std::array<float, 3>> truth;
  for (const auto& p : milk.positions) {
    if (p.allFinite()) truth.insert({p.x(), p.y(), p.z()});
  }
  double best_iou = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    std::size_t inter = 0;
    for (std::uint32_t i : scene.clusters[k].indices) {
      const auto& p = cloud.positions[i];
      inter += truth.count({p.x(), p.y(), p.z()});
    }
    const double uni = static_cast<double>(scene.clusters[k].indices.size() + truth.size() - inter);
    best_iou = std::max(best_iou, static_cast<double>(inter) / uni);
  }
  EXPECT_GE(best_iou, 0.9);
  RecordProperty("milk_iou", std::to_string(best_iou));
}

TEST(SegmentTableScene, TheSameClustersAtOneAndTwoThreads) {
  WSM_REQUIRE_DATA(path, "pcl_table_scenes/milk_cartoon_all_small_clorox.pcd");
  const core::Cloud cloud = io::read_pcd(path);
  const auto a_planes = planes::extract_planes(cloud, {}, {.threads = 1});
  const auto b_planes = planes::extract_planes(cloud, {}, {.threads = 2});
  const TableScene a = segment_table_scene(cloud, a_planes.planes, {.threads = 1});
  const TableScene b = segment_table_scene(cloud, b_planes.planes, {.threads = 2});
  ASSERT_EQ(a.clusters.size(), b.clusters.size());
  for (std::size_t k = 0; k < a.clusters.size(); ++k) EXPECT_EQ(a.clusters[k].indices, b.clusters[k].indices);
}

}  // namespace
}  // namespace wsm::segment
