// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>
#include <limits>

#include "support/test_support.h"
#include "wsm/core/cloud.h"
#include "wsm/core/status.h"

namespace wsm::core {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(Cloud, OrganizedStartsAllInvalid) {
  const Cloud c = Cloud::organized(4, 3);
  EXPECT_EQ(c.size(), 12u);
  EXPECT_TRUE(c.is_organized());
  EXPECT_EQ(c.count_finite(), 0u);
  EXPECT_FALSE(c.bounds().valid);
  EXPECT_EQ(c.index(3, 2), 11u);
}

TEST(Cloud, BoundsAndCountSkipNaNAndInf) {
  Cloud c = Cloud::unorganized(5);
  c.positions[0] = {1, 2, 3};
  c.positions[1] = {-1, 5, 0};
  c.positions[2] = {kNaN, 0, 0};
  c.positions[3] = {0, kInf, 0};
  c.positions[4] = {0.5f, 0.5f, -2};
  EXPECT_EQ(c.count_finite(), 3u);
  const Bounds3 b = c.bounds();
  ASSERT_TRUE(b.valid);
  EXPECT_EQ(b.min, Eigen::Vector3d(-1, 0.5, -2));
  EXPECT_EQ(b.max, Eigen::Vector3d(1, 5, 3));
}

TEST(Cloud, EmptyCloudIsConsistentAndHasNoBounds) {
  const Cloud c;
  EXPECT_TRUE(c.empty());
  EXPECT_FALSE(c.bounds().valid);
  EXPECT_NO_THROW(c.check_consistent("test"));
}

TEST(Cloud, FieldNamesFollowAttributes) {
  Cloud c = Cloud::unorganized(2);
  EXPECT_EQ(c.field_names(), (std::vector<std::string>{"x", "y", "z"}));
  c.colors.resize(2);
  c.normals.resize(2);
  c.intensities.resize(2);
  EXPECT_EQ(c.field_names(), (std::vector<std::string>{"x", "y", "z", "rgb", "normal_x",
                                                       "normal_y", "normal_z", "intensity"}));
}

TEST(Cloud, InconsistentArraysAreReported) {
  Cloud c = Cloud::unorganized(3);
  c.colors.resize(2);
  EXPECT_THROW_WITH(c.check_consistent("where"), std::invalid_argument, "colors has 2 entries");
  c.colors.clear();
  c.width = 2;
  EXPECT_THROW_WITH(c.check_consistent("where"), std::invalid_argument, "width*height=2*1");
  c.width = 3;
  c.height = 0;
  EXPECT_THROW(c.check_consistent("where"), std::invalid_argument);
}

TEST(Status, NamesAreStable) {
  EXPECT_EQ(to_string(StatusCode::ok), "ok");
  EXPECT_EQ(to_string(StatusCode::not_converged), "not_converged");
  EXPECT_EQ(to_string(StatusCode::too_few_points), "too_few_points");
  EXPECT_TRUE(Status{}.ok());
  EXPECT_FALSE((Status{StatusCode::not_found, "no plane"}).ok());
}

}  // namespace
}  // namespace wsm::core

namespace wsm::core {
namespace {

TEST(Cloud, TransformedMovesPointsNormalsAndSensorPose) {
  Cloud c = Cloud::unorganized(2);
  c.positions = {{1, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}};
  c.normals = {{1, 0, 0}, {0, 1, 0}};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0, 0, 2);
  const Cloud t = transformed(c, T);
  EXPECT_NEAR((t.positions[0] - Eigen::Vector3f(0, 1, 2)).norm(), 0, 1e-6);
  EXPECT_FALSE(t.positions[1].allFinite());
  EXPECT_NEAR((t.normals[0] - Eigen::Vector3f(0, 1, 0)).norm(), 0, 1e-6);
  EXPECT_NEAR((t.T_cloud_sensor.translation() - Eigen::Vector3d(0, 0, 2)).norm(), 0, 1e-12);
  c.colors.resize(1);
  EXPECT_THROW(static_cast<void>(transformed(c, T)), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::core
