// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "wsm/io/file_error.h"
#include "wsm/io/pose_list.h"

namespace wsm::io {
namespace {

TEST(PoseList, ParsesQuaternionAndMatrixLines) {
  // A 90° turn about z: quaternion (0, 0, sin 45°, cos 45°).
  const double s = std::sqrt(0.5);
  const std::string text = "# arm poses\n\nview_000.png 0.1 0.2 0.3 0 0 " + std::to_string(s) + " " +
                           std::to_string(s) +
                           "\nview_001.png 0 -1 0 0.5  1 0 0 0  0 0 1 0.25  0 0 0 1\n";
  const auto poses = parse_pose_list(text, "arm.txt");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].name, "view_000.png");
  EXPECT_TRUE(poses[0].pose.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE((poses[0].pose.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-5));
  EXPECT_TRUE((poses[1].pose.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_NEAR(poses[1].pose.translation().z(), 0.25, 1e-12);
  // Written and read back: the same poses.
  const auto back = parse_pose_list(encode_pose_list(poses), "again");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[1].pose.isApprox(poses[1].pose, 1e-8));
}

TEST(PoseList, MalformedLinesNameTheLine) {
  const auto fails_on_line = [](const std::string& text, const std::string& line) {
    try {
      (void)parse_pose_list(text, "arm.txt");
    } catch (const FileError& e) {
      return std::string(e.what()).find("line " + line) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(fails_on_line("a 0 0 0 0 0 0 1\nb 1 2 3\n", "2"));                   // too few numbers
  EXPECT_TRUE(fails_on_line("a 0 0 0 0 0 0 2\n", "1"));                            // quaternion not unit
  EXPECT_TRUE(fails_on_line("a 0 0 nan 0 0 0 1\n", "1"));                          // NaN
  EXPECT_TRUE(fails_on_line("a 0 0 inf 0 0 0 1\n", "1"));                          // Inf
  EXPECT_TRUE(fails_on_line("a 0 0 0 0 0 0 1\na 0 0 0 0 0 0 1\n", "2"));           // repeated name
  EXPECT_TRUE(fails_on_line("a 2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n", "1"));          // scaled matrix
  EXPECT_TRUE(parse_pose_list("", "empty").empty());
}

}  // namespace
}  // namespace wsm::io
