// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include "support/test_support.h"
#include "wsm/io/dataset.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"

namespace wsm::io {
namespace {

TEST(Dataset, PoseMatrixParsing) {
  const core::Pose p = parse_pose_matrix("1 0 0 0.5\n0 1 0 -1\n0 0 1 2\n0 0 0 1\n", "p.txt");
  EXPECT_EQ(p.translation(), Eigen::Vector3d(0.5, -1, 2));
  EXPECT_THROW_WITH(parse_pose_matrix("1 0 0 0\n0 1 0 0\n0 0 1 0\n", "p.txt"), FileError, "needs 16 numbers");
  EXPECT_THROW_WITH(parse_pose_matrix("1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1", "p.txt"), FileError, "last row");
  EXPECT_THROW_WITH(parse_pose_matrix("2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", "p.txt"), FileError, "not a rotation");
  EXPECT_THROW_WITH(parse_pose_matrix("nan 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1", "p.txt"), FileError, "finite");
}

TEST(Dataset, UnknownOrMissingFolders) {
  test::ScratchDir dir;
  EXPECT_THROW_WITH(open_dataset(dir.path()), FileError, "is not a known dataset layout");
  EXPECT_THROW_WITH(open_dataset(dir / "absent"), FileError, "is not a folder");
  write_file_atomic(dir / "scene_camera.json", "{ broken");
  std::filesystem::create_directories(dir / "rgb");
  EXPECT_THROW_WITH(open_dataset(dir.path()), FileError, "not valid JSON");
}

TEST(Dataset, TumSequenceAssociatesByTimestamp) {
  // Depth at t = 1, 2, 3 s; colour at 1.005 (5 ms off: paired), 2.03 (30 ms: no pair, frame
  // dropped) and 2.999; ground truth at 0.999 (pose A) and 3.0 (pose B).
  test::ScratchDir dir;
  std::filesystem::create_directories(dir / "rgb");
  std::filesystem::create_directories(dir / "depth");
  core::ImageF32 depth(4, 3, 1, 1.0f);  // 1 m = raw 5000
  for (const char* t : {"1.000000", "2.000000", "3.000000"}) {
    write_depth_png(dir / (std::string("depth/") + t + ".png"), depth, 1.0 / 5000);
  }
  for (const char* t : {"1.005000", "2.030000", "2.999000"}) {
    write_image(dir / (std::string("rgb/") + t + ".png"), core::ImageU8(4, 3, 3, 50));
  }
  write_file_atomic(dir / "depth.txt", "# depth maps\n1.000000 depth/1.000000.png\n2.000000 depth/2.000000.png\n"
                                       "3.000000 depth/3.000000.png\n");
  write_file_atomic(dir / "rgb.txt", "# color images\n1.005000 rgb/1.005000.png\n2.030000 rgb/2.030000.png\n"
                                     "2.999000 rgb/2.999000.png\n");
  write_file_atomic(dir / "groundtruth.txt", "# timestamp tx ty tz qx qy qz qw\n0.999 1 2 3 0 0 0 1\n"
                                             "3.0 -1 0 0.5 0 0 0.7071068 0.7071068\n");
  const auto ds = open_dataset(dir.path());
  EXPECT_EQ(ds->kind(), DatasetKind::tum_sequence);
  ASSERT_EQ(ds->size(), 2u);
  const Frame a = ds->read(0);
  const Frame b = ds->read(1);
  EXPECT_EQ(a.name, "1.000000");
  EXPECT_EQ(b.name, "3.000000");
  EXPECT_FLOAT_EQ(a.depth.at(2, 1), 1.0f);
  EXPECT_EQ(a.color.at(0, 0, 1), 50);
  ASSERT_TRUE(a.T_world_camera && b.T_world_camera);
  EXPECT_EQ(a.T_world_camera->translation(), Eigen::Vector3d(1, 2, 3));
  // Pose B turns 90 degrees about z.
  EXPECT_NEAR(b.T_world_camera->linear()(1, 0), 1.0, 1e-6);
  EXPECT_EQ(a.camera->width, 4);
  write_file_atomic(dir / "depth.txt", "1.0\n");
  EXPECT_THROW_WITH(open_dataset(dir.path()), FileError, "line 1 is not 'timestamp' + 1 values");
}

TEST(Dataset, SimStereoViewHasTheRightImageAndBaseline) {
  // A lone `wsm sim --sensor stereo` view folder as scene_writer.cpp lays it out.
  test::ScratchDir dir;
  CameraInfo info;
  info.camera = core::PinholeCamera{525, 525, 3.5, 2.5, 8, 6};
  write_intrinsics(dir / "intrinsics.json", info);
  write_image(dir / "left.png", core::ImageU8(8, 6, 3, 40));
  write_image(dir / "right.png", core::ImageU8(8, 6, 3, 90));
  write_file_atomic(dir / "stereo.json", R"({"fx": 525, "baseline_m": 0.12, "rectified": true})");
  const auto ds = open_dataset(dir.path());
  EXPECT_EQ(ds->kind(), DatasetKind::wsm_sim);
  const Frame f = ds->read(0);
  EXPECT_EQ(f.color.at(7, 5, 2), 40);
  ASSERT_EQ(f.right.width, 8);
  EXPECT_EQ(f.right.at(7, 5, 2), 90);
  EXPECT_DOUBLE_EQ(f.baseline_m, 0.12);
  EXPECT_TRUE(f.depth.empty());
  ASSERT_TRUE(f.camera);
  EXPECT_EQ(f.camera->width, 8);

  write_file_atomic(dir / "stereo.json", R"({"baseline_m": -0.12})");
  EXPECT_THROW_WITH(ds->read(0), FileError, "baseline_m=-0.12");
  write_file_atomic(dir / "stereo.json", R"({"fx": 525})");
  EXPECT_THROW_WITH(ds->read(0), FileError, "has no numeric baseline_m");
  write_file_atomic(dir / "stereo.json", R"({"baseline_m": 0.12})");
  write_image(dir / "right.png", core::ImageU8(4, 6, 3, 90));
  EXPECT_THROW_WITH(ds->read(0), FileError, "differs in size");
}

TEST(DatasetData, SevenScenesFramesCarryTheirGroundTruthPose) {
  WSM_REQUIRE_DATA(folder, "sevenscenes_redkitchen");
  const auto ds = open_dataset(folder);
  EXPECT_EQ(ds->kind(), DatasetKind::seven_scenes);
  ASSERT_EQ(ds->size(), 100u);
  const Frame f = ds->read(0);
  EXPECT_EQ(f.name, "frame-000000");
  ASSERT_TRUE(f.camera && f.T_world_camera);
  EXPECT_DOUBLE_EQ(f.camera->fx, 585);
  // frame-000000.pose.txt: first row 0.9093129 0.2726223 -0.3142243 -0.3404563. The file's
  // rotation is orthonormal only to about 1e-4, and the reader makes it exactly orthonormal.
  EXPECT_NEAR(f.T_world_camera->matrix()(0, 0), 0.9093129, 1e-4);
  EXPECT_NEAR(f.T_world_camera->translation().x(), -0.3404563, 1e-7);
  EXPECT_EQ(f.color.width, 640);
  EXPECT_EQ(f.depth.width, 640);
  EXPECT_THROW(ds->read(100), std::out_of_range);
}

TEST(DatasetData, TumPairs) {
  WSM_REQUIRE_DATA(folder, "tum_desk_rgbd_pair");
  const auto ds = open_dataset(folder);
  EXPECT_EQ(ds->kind(), DatasetKind::tum_pairs);
  ASSERT_EQ(ds->size(), 2u);
  const Frame f = ds->read(1);
  EXPECT_EQ(f.name, "2");
  EXPECT_DOUBLE_EQ(f.camera->fx, 520.9);
  EXPECT_EQ(f.color.channels, 3);
}

TEST(DatasetData, BopSceneGroundTruthObjectPoses) {
  WSM_REQUIRE_DATA(folder, "bop_lmo_scene2/test/000002");
  const auto ds = open_dataset(folder);
  EXPECT_EQ(ds->kind(), DatasetKind::bop_scene);
  EXPECT_EQ(ds->size(), 20u);  // the 20 images present of the 200 in scene_gt.json
  const Frame f = ds->read(0);
  EXPECT_EQ(f.name, "000003");
  ASSERT_EQ(f.objects.size(), 8u);
  // scene_gt.json, image 3, object 1: cam_t_m2c = [161.68945982, -113.74032768, 1112.83112737] mm.
  EXPECT_EQ(f.objects[0].object_id, 1);
  EXPECT_NEAR(f.objects[0].T_camera_object.translation().x(), 0.16168945982, 1e-9);
  EXPECT_NEAR(f.objects[0].T_camera_object.translation().z(), 1.11283112737, 1e-9);
  EXPECT_NEAR(f.camera->fx, 572.4114, 1e-9);
  // The object's centre projects inside the image.
  const auto uv = f.camera->project(f.objects[0].T_camera_object.translation());
  ASSERT_TRUE(uv);
  EXPECT_TRUE(f.camera->contains(*uv));
}

TEST(DatasetData, BopModelsInfoInMetres) {
  WSM_REQUIRE_DATA(path, "bop_lmo_scene2/models/models_info.json");
  const auto models = read_bop_models_info(path);
  ASSERT_EQ(models.size(), 8u);
  EXPECT_EQ(models[0].object_id, 1);
  EXPECT_NEAR(models[0].diameter_m, 0.102099, 1e-9);
}

TEST(DatasetData, PcdSequenceWithGrabberIntrinsics) {
  WSM_REQUIRE_DATA(folder, "pcl_kinect_grabber_frames");
  const auto ds = open_dataset(folder);
  EXPECT_EQ(ds->kind(), DatasetKind::pcd_sequence);
  ASSERT_EQ(ds->size(), 3u);
  const Frame f = ds->read(2);
  ASSERT_TRUE(f.camera);
  EXPECT_DOUBLE_EQ(f.camera->fx, 525);
  EXPECT_EQ(f.cloud.width, 640u);
  // The grabber cloud is organized: its finite points project back onto their own pixels.
  std::size_t checked = 0;
  for (std::size_t v = 0; v < 480; v += 37) {
    for (std::size_t u = 0; u < 640; u += 41) {
      const Eigen::Vector3f p = f.cloud.positions[f.cloud.index(u, v)];
      if (!p.allFinite()) continue;
      const auto uv = f.camera->project(p.cast<double>());
      ASSERT_TRUE(uv);
      EXPECT_NEAR(uv->x(), double(u), 1.0);
      EXPECT_NEAR(uv->y(), double(v), 1.0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50u);
}

}  // namespace
}  // namespace wsm::io
