// SPDX-License-Identifier: BSD-3-Clause
// False positives on real images: none of the simulator's known objects is in these scenes
// (7-Scenes kitchen, TUM desk, the PCL table scenes), so the catalog database must report no
// detections. Skips when ../shared/data is absent.
#include <gtest/gtest.h>

#include "support/recognition_eval.h"
#include "support/test_support.h"
#include "wsm/io/dataset.h"
#include "wsm/io/pcd.h"

namespace wsm::recognize {
namespace {

void expect_no_detections(const core::ImageU8& image, const core::Cloud& cloud, std::optional<core::PinholeCamera> camera,
                          const std::string& what) {
  const features::KeypointSet keys = features::rgbd_keypoints(image, cloud, {}, {.focal_px = camera ? camera->fx : 0.0});
  ASSERT_GT(keys.size(), 100U) << what << ": a real frame has texture";
  const Recognizer rec(test::catalog_database());
  const Recognition r = rec.recognize({.keypoints = &keys, .cloud = &cloud, .camera = camera});
  EXPECT_TRUE(r.detections.empty()) << what << ": " << r.detections.size() << " detections, first "
                                    << (r.detections.empty() ? "" : r.detections[0].model) << " with "
                                    << (r.detections.empty() ? 0 : r.detections[0].matches) << " matches";
}

void check_dataset(const std::string& folder, std::initializer_list<std::size_t> frames) {
  const auto path = test::data_dir() / folder;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  const auto ds = io::open_dataset(path);
  for (const std::size_t i : frames) {
    if (i >= ds->size()) continue;
    const io::Frame f = ds->read(i);
    ASSERT_TRUE(f.camera);
    expect_no_detections(f.color, core::cloud_from_rgbd(f.depth, f.color, *f.camera), f.camera, folder + " " + f.name);
  }
}

void check_pcd(const std::string& file) {
  const auto path = test::data_dir() / "pcl_table_scenes" / file;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  const core::Cloud cloud = io::read_pcd(path);
  ASSERT_TRUE(cloud.is_organized() && cloud.has_colors());
  const core::ImageU8 image = core::color_image(cloud);
  expect_no_detections(image, cloud, std::nullopt, file);
}

TEST(RecognitionReal, SevenScenesKitchen) { check_dataset("sevenscenes_redkitchen", {0, 33, 66, 99}); }
TEST(RecognitionReal, TumDesk) { check_dataset("tum_desk_rgbd_pair", {0, 1}); }
TEST(RecognitionReal, PclMilkScene) { check_pcd("milk_cartoon_all_small_clorox.pcd"); }
TEST(RecognitionReal, PclMugScene) { check_pcd("table_scene_mug_stereo_textured.pcd"); }

}  // namespace
}  // namespace wsm::recognize
