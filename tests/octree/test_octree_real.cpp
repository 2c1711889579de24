// SPDX-License-Identifier: BSD-3-Clause
// The obstacle octree on real data: PCL's mug scene (one stereo view, table plane removed) and
// ten 7-Scenes frames fused with their ground-truth camera poses.
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/dataset.h"
#include "wsm/io/pcd.h"
#include "wsm/octree/build.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/segment/table_scene.h"

namespace wsm::octree {
namespace {

TEST(OctreeReal, MugOccupiedFreeInFrontUnknownBehind) {
  WSM_REQUIRE_DATA(path, "pcl_table_scenes/table_scene_mug_stereo_textured.pcd");
  const core::Cloud cloud = io::read_pcd(path);  // camera frame (its VIEWPOINT is not the sensor's)
  const auto camera = core::fit_pinhole(cloud);
  ASSERT_TRUE(camera);
  const planes::PlaneExtraction planes = planes::extract_planes(cloud, {});
  const segment::TableScene scene = segment::segment_table_scene(cloud, planes.planes);
  ASSERT_EQ(scene.status, core::StatusCode::ok);
  ASSERT_FALSE(scene.clusters.empty());
  const segment::ObjectCluster& mug = scene.clusters.front();
  const core::Plane& table = planes.planes[static_cast<std::size_t>(scene.table.index)].plane;
  std::vector<std::uint8_t> keep(cloud.size(), 1);
  for (std::uint32_t i : planes.planes[static_cast<std::size_t>(scene.table.index)].inliers) keep[i] = 0;

  OctreeBuilder b(OctreeParams{}, LocalitySphere{mug.centroid, 0.3});
  b.add_view(make_view(cloud, *camera, core::Pose::Identity(), keep));
  const Octree t = b.build();

  // The mug: all its points in occupied cells.
  std::size_t occupied = 0;
  for (std::uint32_t i : mug.indices) occupied += t.state_at(cloud.positions[i].cast<double>()) == CellState::occupied;
  EXPECT_EQ(occupied, mug.indices.size());

  // Along the ray from the camera through the mug's upper half: free in front of its surface,
  // unknown just behind it (hidden by the mug, above the table).
  const Eigen::Vector3d dir = (mug.centroid + 0.035 * table.normal).normalized();
  double front = std::numeric_limits<double>::infinity();
  for (std::uint32_t i : mug.indices) {
    const Eigen::Vector3d p = cloud.positions[i].cast<double>();
    if ((p - p.dot(dir) * dir).norm() < 0.01) front = std::min(front, p.norm());
  }
  ASSERT_TRUE(std::isfinite(front));
  for (double d = 0.0; d < 0.3; d += 0.01) std::printf("%d", static_cast<int>(t.state_at((front - d) * dir)));
  std::printf(" (states from the mug's front toward the camera, 1 cm steps)\n");
  for (double before : {0.1, 0.2, 0.4}) {
    EXPECT_EQ(t.state_at((front - before) * dir), CellState::empty) << before << " m in front of the mug";
  }
  const Eigen::Vector3d behind = (front + 0.09) * dir;  // past the mug's ~8 cm body
  std::printf("mug front at %.3f m; behind point %.3f m above the table\n", front, table.signed_distance(behind));
  ASSERT_GT(table.signed_distance(behind), 0.01) << "the test point must be above the table";
  EXPECT_EQ(t.state_at(behind), CellState::unknown);
  // Beside the mug, in front of the table top, seen free.
  const Eigen::Vector3d beside = mug.centroid + 0.15 * mug.obb.T_cloud_box.linear().col(0) +
                                 0.03 * table.normal;
  EXPECT_NE(t.state_at(beside), CellState::occupied);
}

TEST(OctreeReal, SevenScenesFusionIsConsistent) {
  WSM_REQUIRE_DATA(folder, "sevenscenes_redkitchen");
  const auto dataset = io::open_dataset(folder);
  ASSERT_GE(dataset->size(), 100u);
  // Fuse frames 0, 10, ..., 90; check frames 5, 15, ..., 95 against the tree: their points
  // (in the world by their own ground-truth poses) lie in occupied or unknown cells, never in
  // space another frame saw free, up to the poses' and the sensor's errors.
  std::vector<core::Cloud> held_out;
  std::vector<core::Pose> held_out_pose;
  OctreeParams params;
  params.finest_leaf_m = 0.02;
  std::optional<OctreeBuilder> builder;
  std::size_t unknown_1 = 0;
  for (std::size_t i = 0; i < 100; i += 5) {
    const io::Frame f = dataset->read(i);
    ASSERT_TRUE(f.camera && f.T_world_camera);
    const core::Cloud cloud = core::cloud_from_depth(f.depth, *f.camera);
    if (i % 10 == 5) {
      held_out.push_back(cloud);
      held_out_pose.push_back(*f.T_world_camera);
      continue;
    }
    if (!builder) {
      // The locality sphere around the point at the centre of the first image.
      const Eigen::Vector3f c = cloud.positions[cloud.index(320, 240)];
      ASSERT_TRUE(c.allFinite());
      builder.emplace(params, LocalitySphere{*f.T_world_camera * c.cast<double>(), 0.5});
    }
    builder->add_view(make_view(cloud, *f.camera, *f.T_world_camera));
    if (i == 0) unknown_1 = builder->build().counts().unknown;
  }
  const Octree t = builder->build();
  const auto counts = t.counts();
  EXPECT_GT(counts.occupied, 2000u);
  EXPECT_GT(counts.empty, 5000u);
  EXPECT_LT(counts.unknown, unknown_1);  // more views, less unknown
  std::size_t points = 0, in_empty = 0;
  for (std::size_t k = 0; k < held_out.size(); ++k) {
    for (std::size_t i = 0; i < held_out[k].size(); i += 7) {
      if (!held_out[k].is_finite(i)) continue;
      ++points;
      in_empty += t.state_at(held_out_pose[k] * held_out[k].positions[i].cast<double>()) == CellState::empty;
    }
  }
  const double share = static_cast<double>(in_empty) / static_cast<double>(points);
  std::printf("7-Scenes, 10 frames fused: %zu occupied, %zu empty, %zu unknown leaves (one frame: %zu unknown); "
              "held-out points in empty cells: %.4f of %zu\n",
              counts.occupied, counts.empty, counts.unknown, unknown_1, share, points);
  EXPECT_LT(share, 0.01);
}

}  // namespace
}  // namespace wsm::octree
