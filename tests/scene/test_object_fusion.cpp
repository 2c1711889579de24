// SPDX-License-Identifier: BSD-3-Clause
// Merging known-object detections across views, against analytic poses.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "wsm/scene/object_fusion.h"

namespace wsm::scene {
namespace {

recognize::Detection detection(const std::string& model, const core::Pose& T_camera_object, int matches) {
  recognize::Detection d;
  d.model = model;
  d.T_scene_object = T_camera_object;
  d.matches = matches;
  d.score = matches;
  return d;
}

TEST(ObjectFusion, TheSameObjectSeenTwiceIsOneObjectAtTheWeightedMean) {
  core::Pose T_world_object = core::Pose::Identity();
  T_world_object.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  T_world_object.pretranslate(Eigen::Vector3d(0.3, 0.1, 0.75));
  core::Pose cam_a = core::Pose::Identity(), cam_b = core::Pose::Identity();
  cam_a.pretranslate(Eigen::Vector3d(0, -0.8, 1.2));
  cam_b.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  cam_b.pretranslate(Eigen::Vector3d(0.4, -0.7, 1.2));
  // View a sees it 6 mm off along x with 30 matches; view b 3 mm off along −x with 60.
  core::Pose seen_a = T_world_object, seen_b = T_world_object;
  seen_a.pretranslate(Eigen::Vector3d(0.006, 0, 0));
  seen_b.pretranslate(Eigen::Vector3d(-0.003, 0, 0));
  std::vector<FusedObject> objects;
  const std::vector<recognize::Detection> da{detection("mug", cam_a.inverse() * seen_a, 30)};
  const std::vector<recognize::Detection> db{detection("mug", cam_b.inverse() * seen_b, 60),
                                             detection("can", cam_b.inverse() * T_world_object * core::Pose(Eigen::Translation3d(0.2, 0, 0)), 10)};
  merge_detections(objects, da, cam_a);
  merge_detections(objects, db, cam_b);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].model, "mug");
  EXPECT_EQ(objects[0].views, 2);
  // (30 · 6 − 60 · 3) / 90 = 0 mm.
  EXPECT_LT((objects[0].T_world_object.translation() - T_world_object.translation()).norm(), 1e-9);
  EXPECT_LT(Eigen::AngleAxisd(objects[0].T_world_object.linear().transpose() * T_world_object.linear()).angle(), 1e-9);
  EXPECT_EQ(objects[1].model, "can");
  EXPECT_EQ(objects[1].views, 1);
}

TEST(ObjectFusion, FarApartOrAnotherModelStaysSeparate) {
  std::vector<FusedObject> objects;
  const core::Pose I = core::Pose::Identity();
  core::Pose far = I;
  far.pretranslate(Eigen::Vector3d(0.2, 0, 0));
  const std::vector<recognize::Detection> a{detection("mug", I, 10)};
  const std::vector<recognize::Detection> b{detection("mug", far, 10), detection("can", I, 10)};
  merge_detections(objects, a, I);
  merge_detections(objects, b, I);
  EXPECT_EQ(objects.size(), 3u);
  // A flipped orientation (a symmetric object's free turn) refines the position only.
  core::Pose flipped = I;
  flipped.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  flipped.pretranslate(Eigen::Vector3d(0.01, 0, 0));
  const std::vector<recognize::Detection> c{detection("mug", flipped, 10)};
  merge_detections(objects, c, I);
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_EQ(objects[0].views, 2);
  EXPECT_NEAR(objects[0].T_world_object.translation().x(), 0.005, 1e-9);
  EXPECT_LT(Eigen::AngleAxisd(objects[0].T_world_object.linear()).angle(), 1e-9);
  // No detections: nothing changes.
  merge_detections(objects, {}, I);
  EXPECT_EQ(objects.size(), 3u);
}

}  // namespace
}  // namespace wsm::scene
