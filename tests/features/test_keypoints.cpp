// SPDX-License-Identifier: BSD-3-Clause
// 3D SIFT keypoints against the simulator's ground-truth depth: RGB-D lifting and stereo-sis
// triangulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/features/keypoints.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::features {
namespace {

const core::PinholeCamera kCam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};

struct SimView {
  sim::Scene scene;
  sim::SensorFrame frame;
};

SimView simulate(sim::SensorKind kind, bool noise, double distance_m = 0.8) {
  SimView s;
  s.scene = sim::generate_scene({.seed = 5, .known_objects = 3, .clutter_objects = 2});
  render::Renderer r;
  sim::SceneRenderer sr(r, s.scene);
  const Eigen::Vector3d t = s.scene.target().T_world_object.translation();
  const core::Pose pose = sim::views_around(t, 1, distance_m, 0.8, 0, t - Eigen::Vector3d(0, 1, 0)).front();
  sim::Random rng(3);
  s.frame = sim::simulate_view(sr, kCam, pose, {.kind = kind, .noise = noise}, rng);
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(Keypoints, RgbdLiftMatchesTrueDepth) {
  const SimView s = simulate(sim::SensorKind::rgbd, true);
  const KeypointSet kp2 = detect_sift(s.frame.color);
  ASSERT_GT(kp2.size(), 300U);
  const core::Cloud cloud = core::cloud_from_depth(s.frame.depth, s.frame.camera);
  const KeypointSet kp = lift_with_depth(kp2, cloud);
  EXPECT_GT(kp.size(), kp2.size() * 7 / 10);
  std::vector<double> err;
  int with_normal = 0;
  for (const Keypoint3D& k : kp.keypoints) {
    const int u = static_cast<int>(std::lround(k.pixel.x())), v = static_cast<int>(std::lround(k.pixel.y()));
    const float z = s.frame.true_depth.at(u, v);
    if (std::isfinite(z)) err.push_back(std::fabs(k.position.z() - z));
    if (k.normal.allFinite()) {
      ++with_normal;
      EXPECT_NEAR(k.normal.norm(), 1.0, 1e-4);
      EXPECT_LT(k.normal.dot(k.position), 0.0f);  // faces the camera
    }
  }
  // Structured-light noise at 0.6–1.5 m: σ ≈ 1.2–4 mm plus quantization.
  EXPECT_LT(median(err), 0.004);
  EXPECT_GT(with_normal, static_cast<int>(kp.size() * 8 / 10));
  kp.check_consistent("test");
}

TEST(Keypoints, StereoSisTriangulatesAtTrueDepth) {
  const SimView s = simulate(sim::SensorKind::stereo, true);
  ASSERT_FALSE(s.frame.right.empty());
  const KeypointSet l = detect_sift(s.frame.color), r = detect_sift(s.frame.right);
  const KeypointSet kp = match_stereo(l, r, s.frame.camera, s.frame.baseline_m);
  ASSERT_GT(kp.size(), 150U);
  std::vector<double> rel;
  int bad = 0;
  for (const Keypoint3D& k : kp.keypoints) {
    const float z = s.frame.true_depth.at(static_cast<int>(std::lround(k.pixel.x())),
                                          static_cast<int>(std::lround(k.pixel.y())));
    if (!std::isfinite(z)) continue;
    const double e = std::fabs(k.position.z() - z);
    rel.push_back(e / z);
    // A 1 px disparity error at depth z is z²/(f·b) in depth.
    if (e > z * z / (kCam.fx * s.frame.baseline_m)) ++bad;
  }
  EXPECT_LT(median(rel), 0.005);
  EXPECT_LT(bad, static_cast<int>(kp.size() / 20));  // spurious matches pruned
}

TEST(Keypoints, StereoEpipolarPruning) {
  // Every right keypoint moved off its epipolar line by 5 px: the true matches are gone and
  // nearly nothing else passes (a few look-alikes within the 1.5 px band may).
  const SimView s = simulate(sim::SensorKind::stereo, false);
  const KeypointSet l = detect_sift(s.frame.color);
  KeypointSet r = detect_sift(s.frame.right);
  const std::size_t matched = match_stereo(l, r, s.frame.camera, s.frame.baseline_m).size();
  EXPECT_GT(matched, 100U);
  for (Keypoint3D& k : r.keypoints) k.pixel.y() += 5;
  EXPECT_LT(match_stereo(l, r, s.frame.camera, s.frame.baseline_m).size(), matched / 20);
}

TEST(Keypoints, SameResultEveryRun) {
  const SimView s = simulate(sim::SensorKind::rgbd, false);
  const KeypointSet a = detect_sift(s.frame.color), b = detect_sift(s.frame.color);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.descriptors, b.descriptors);
}

TEST(Keypoints, MaskRestrictsDetection) {
  const SimView s = simulate(sim::SensorKind::rgbd, false);
  core::ImageU8 mask(kCam.width, kCam.height, 1);
  for (int v = 0; v < kCam.height; ++v) {
    for (int u = 0; u < kCam.width / 2; ++u) mask.at(u, v) = 255;
  }
  const KeypointSet kp = detect_sift(s.frame.color, {}, &mask);
  ASSERT_FALSE(kp.empty());
  for (const Keypoint3D& k : kp.keypoints) EXPECT_LT(k.pixel.x(), kCam.width / 2 + 2);
}

TEST(Keypoints, BadInputs) {
  EXPECT_THROW(detect_sift(core::ImageU8{}), std::invalid_argument);
  EXPECT_THROW(detect_sift(core::ImageU8(8, 8, 1)), std::invalid_argument);
  EXPECT_THROW(detect_sift(core::ImageU8(64, 64, 2)), std::invalid_argument);
  EXPECT_THROW(detect_sift(core::ImageU8(64, 64, 1), {.sigma = -1}), std::invalid_argument);
  const core::ImageU8 wrong_mask(32, 32, 1);
  EXPECT_THROW(detect_sift(core::ImageU8(64, 64, 1), {}, &wrong_mask), std::invalid_argument);
  // A flat image has no keypoints: an empty set, not an error.
  EXPECT_TRUE(detect_sift(core::ImageU8(64, 64, 3)).empty());

  KeypointSet broken;
  broken.keypoints.resize(2);
  const core::Cloud organized = core::Cloud::organized(4, 4);
  EXPECT_THROW(lift_with_depth(broken, organized), std::invalid_argument);
  EXPECT_THROW(lift_with_depth(KeypointSet{}, core::Cloud{}), std::invalid_argument);
  // All depth missing: every keypoint dropped.
  KeypointSet one;
  one.keypoints.push_back({.pixel = {1, 1}});
  one.descriptors.resize(kDescriptorSize);
  const core::Cloud nan_cloud = core::Cloud::organized(4, 4);
  EXPECT_TRUE(lift_with_depth(one, nan_cloud).empty());
  // Keypoints outside the cloud are dropped, not read out of bounds.
  one.keypoints[0].pixel = {100, -3};
  EXPECT_TRUE(lift_with_depth(one, nan_cloud).empty());

  EXPECT_THROW(match_stereo(one, one, kCam, 0.0), std::invalid_argument);
  EXPECT_THROW(match_stereo(one, one, kCam, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(match_stereo(one, one, kCam, 0.1, {.min_depth_m = 2, .max_depth_m = 1}), std::invalid_argument);
  EXPECT_THROW(match_stereo(broken, one, kCam, 0.1), std::invalid_argument);
  EXPECT_TRUE(match_stereo(KeypointSet{}, one, kCam, 0.1).empty());
  // Non-finite pixels take no part (no sort on NaN, no read at a rounded NaN).
  KeypointSet nan_kp = one;
  nan_kp.keypoints[0].pixel = {std::numeric_limits<float>::quiet_NaN(), 3};
  nan_kp.keypoints[0].scale = 2;
  EXPECT_TRUE(lift_with_depth(nan_kp, nan_cloud).empty());
  EXPECT_TRUE(match_stereo(nan_kp, nan_kp, kCam, 0.1).empty());
  // A dense cloud that is not what it claims to be.
  core::Cloud short_dense = core::Cloud::organized(kCam.width, kCam.height);
  short_dense.positions.pop_back();
  EXPECT_THROW(match_stereo(one, one, kCam, 0.1, {}, &short_dense), std::invalid_argument);
  // RGB-D keypoints need the image and the cloud registered pixel for pixel.
  EXPECT_THROW(rgbd_keypoints(core::ImageU8(64, 48, 3), core::Cloud::organized(32, 24)), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::features
