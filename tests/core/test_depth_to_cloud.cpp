// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include "support/test_support.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/pose.h"

namespace wsm::core {
namespace {

const PinholeCamera kCam{500, 500, 3.5, 2.5, 8, 6};

TEST(DepthToCloud, ColorImageIsTheInverseOfColouring) {
  const PinholeCamera cam{50, 50, 3.5, 2.5, 8, 6, 0.1, 10};
  ImageU8 color(8, 6, 3);
  for (std::size_t i = 0; i < color.data.size(); ++i) color.data[i] = static_cast<std::uint8_t>(i * 7);
  const Cloud cloud = cloud_from_rgbd(ImageF32(8, 6, 1, 1.0f), color, cam);
  EXPECT_EQ(color_image(cloud).data, color.data);
  EXPECT_THROW(color_image(cloud_from_depth(ImageF32(8, 6, 1, 1.0f), cam)), std::invalid_argument);  // no colours
  EXPECT_THROW(color_image(Cloud::unorganized(3)), std::invalid_argument);
}

TEST(DepthToCloud, FrontoParallelPlaneBackProjectsAnalytically) {
  // Every pixel at z = 2 m: x = (u - cx)/fx · 2, y = (v - cy)/fy · 2.
  const ImageF32 depth(8, 6, 1, 2.0f);
  const Cloud c = cloud_from_depth(depth, kCam);
  ASSERT_EQ(c.width, 8u);
  ASSERT_EQ(c.height, 6u);
  EXPECT_EQ(c.count_finite(), 48u);
  const Eigen::Vector3f p = c.positions[c.index(7, 0)];
  EXPECT_FLOAT_EQ(p.x(), (7 - 3.5f) / 500 * 2);
  EXPECT_FLOAT_EQ(p.y(), (0 - 2.5f) / 500 * 2);
  EXPECT_FLOAT_EQ(p.z(), 2.0f);
}

TEST(DepthToCloud, InvalidDepthsStayInPlaceAsNaN) {
  ImageF32 depth(8, 6, 1, 1.0f);
  depth.at(1, 1) = std::nanf("");
  depth.at(2, 1) = 0.0f;
  depth.at(3, 1) = -1.0f;
  depth.at(4, 1) = 100.0f;  // beyond far_m = 20
  depth.at(5, 1) = 0.01f;   // nearer than near_m = 0.05
  const Cloud c = cloud_from_depth(depth, kCam);
  EXPECT_EQ(c.size(), 48u);
  EXPECT_EQ(c.count_finite(), 43u);
  for (int u = 1; u <= 5; ++u) EXPECT_FALSE(c.is_finite(c.index(u, 1))) << u;
}

TEST(DepthToCloud, RawMillimetresAndZeroAsMissing) {
  ImageU16 raw(2, 1, 1);
  raw.data = {0, 1500};
  const ImageF32 d = depth_from_raw(raw, 0.001);
  EXPECT_TRUE(std::isnan(d.data[0]));
  EXPECT_FLOAT_EQ(d.data[1], 1.5f);
  EXPECT_THROW_WITH(depth_from_raw(raw, 0), std::invalid_argument, "metres_per_unit=0");
}

TEST(DepthToCloud, ColorsFollowPixels) {
  ImageF32 depth(8, 6, 1, 1.0f);
  ImageU8 color(8, 6, 3);
  color.at(6, 4, 0) = 10;
  color.at(6, 4, 1) = 20;
  color.at(6, 4, 2) = 30;
  const Cloud c = cloud_from_rgbd(depth, color, kCam);
  ASSERT_TRUE(c.has_colors());
  EXPECT_EQ(c.colors[c.index(6, 4)], (Rgb8{10, 20, 30}));
}

TEST(DepthToCloud, SizeAndChannelMismatchesAreRejected) {
  EXPECT_THROW_WITH(cloud_from_depth(ImageF32(4, 6, 1), kCam), std::invalid_argument, "depth is 4x6");
  EXPECT_THROW(cloud_from_depth(ImageF32(8, 6, 2), kCam), std::invalid_argument);
  EXPECT_THROW(cloud_from_rgbd(ImageF32(8, 6, 1), ImageU8(8, 6, 1), kCam), std::invalid_argument);
  PinholeCamera bad = kCam;
  bad.fx = -1;
  EXPECT_THROW(cloud_from_depth(ImageF32(8, 6, 1), bad), std::invalid_argument);
  // An empty camera and image: the camera is invalid, so this is an error, not an empty cloud.
  EXPECT_THROW(cloud_from_depth(ImageF32(), PinholeCamera{}), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::core

namespace wsm::core {
namespace {

TEST(DepthToCloud, FitPinholeRecoversTheCamera) {
  const PinholeCamera cam{520.9, 521.0, 325.1, 249.7, 640, 480};
  ImageF32 depth(640, 480, 1);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) depth.at(u, v) = (u + v) % 7 == 0 ? std::nanf("") : static_cast<float>(0.8 + 0.001 * u);
  const auto fit = fit_pinhole(cloud_from_depth(depth, cam));
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->fx, cam.fx, 1e-2);
  EXPECT_NEAR(fit->fy, cam.fy, 1e-2);
  EXPECT_NEAR(fit->cx, cam.cx, 1e-2);
  EXPECT_NEAR(fit->cy, cam.cy, 1e-2);
  EXPECT_EQ(fit->width, 640);
  // Not a pinhole image once moved out of the camera frame; too few points; unorganized.
  Pose T = Pose::Identity();
  T.translate(Eigen::Vector3d(0.3, 0, 0.2));
  T.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  EXPECT_FALSE(fit_pinhole(transformed(cloud_from_depth(depth, cam), T)));
  EXPECT_FALSE(fit_pinhole(Cloud::organized(20, 4)));
  EXPECT_FALSE(fit_pinhole(Cloud::unorganized(500)));
}

TEST(DepthToCloud, DepthFromCloudInvertsCloudFromDepth) {
  // A ramp of depths with holes: back-projected, then read back as depth, in the camera frame
  // and after moving the cloud (its sensor pose moves with it, so the depths stay).
  const PinholeCamera cam{100, 100, 15.5, 11.5, 32, 24, 0.1, 10};
  ImageF32 depth(32, 24, 1);
  for (int v = 0; v < 24; ++v) {
    for (int u = 0; u < 32; ++u) depth.at(u, v) = (u + v) % 7 == 0 ? std::nanf("") : 0.5f + 0.01f * static_cast<float>(u + v);
  }
  const Cloud cloud = cloud_from_depth(depth, cam);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.2, -0.1, 1.0);
  for (const Cloud& c : {cloud, transformed(cloud, T)}) {
    const ImageF32 back = depth_from_cloud(c);
    ASSERT_EQ(back.width, 32);
    ASSERT_EQ(back.height, 24);
    for (std::size_t i = 0; i < depth.data.size(); ++i) {
      if (std::isnan(depth.data[i])) {
        EXPECT_TRUE(std::isnan(back.data[i])) << i;
      } else {
        EXPECT_NEAR(back.data[i], depth.data[i], 1e-5) << i;
      }
    }
  }
  EXPECT_THROW((void)depth_from_cloud(Cloud::unorganized(10)), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::core
