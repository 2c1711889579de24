// SPDX-License-Identifier: BSD-3-Clause
// Horn's closed-form pose and the pose covariance against analytic cases.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <limits>
#include <random>

#include "wsm/core/pose_fit.h"

namespace wsm::core {
namespace {

core::Pose random_pose(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  return core::make_pose(q.toRotationMatrix(), Eigen::Vector3d(n(rng), n(rng), n(rng)));
}

TEST(HornPose, RecoversExactTransforms) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 50; ++trial) {
    const core::Pose T = random_pose(rng);
    std::vector<Eigen::Vector3d> model, scene;
    for (int i = 0; i < 3 + trial % 20; ++i) {
      model.emplace_back(u(rng), u(rng), u(rng));
      scene.push_back(T * model.back());
    }
    const auto fit = horn_pose(model, scene);
    ASSERT_TRUE(fit.has_value());
    EXPECT_LT(core::translation_error_m(*fit, T), 1e-9);
    EXPECT_LT(core::rotation_error_rad(*fit, T), 1e-7);  // acos near 1 resolves ~1e-8
    EXPECT_NEAR(fit->linear().determinant(), 1.0, 1e-12);  // a rotation, never a reflection
  }
}

TEST(HornPose, LeastSquaresUnderNoise) {
  // Noise of 1 mm on 200 points: the pose error shrinks like σ/√n.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0, 0.001);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const core::Pose T = random_pose(rng);
  std::vector<Eigen::Vector3d> model, scene;
  for (int i = 0; i < 200; ++i) {
    model.emplace_back(u(rng), u(rng), u(rng));
    scene.push_back(T * model.back() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  const auto fit = horn_pose(model, scene);
  ASSERT_TRUE(fit);
  EXPECT_LT(core::translation_error_m(*fit, T), 0.0005);
  EXPECT_LT(core::rotation_error_rad(*fit, T), 0.005);
  // The covariance's translation σ (about the points' centroid) is of the order σ/√n = 0.07 mm.
  const Eigen::Matrix<double, 6, 6> cov = pose_covariance(*fit, model, scene);
  const double sigma_t = std::sqrt(cov(3, 3));
  EXPECT_GT(sigma_t, 0.00003);
  EXPECT_LT(sigma_t, 0.0002);
}

TEST(HornPose, DegenerateInputsGiveNoPose) {
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(horn_pose(two, two));
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_FALSE(horn_pose(line, line));  // collinear: the rotation about the line is free
  const std::vector<Eigen::Vector3d> same = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  EXPECT_FALSE(horn_pose(same, same));
  std::vector<Eigen::Vector3d> nan = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  nan[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(horn_pose(nan, nan));
  const std::vector<Eigen::Vector3d> tri = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_FALSE(horn_pose(tri, two));  // sizes differ
  EXPECT_TRUE(horn_pose(tri, tri));
  // Two pairs do not constrain a pose: the covariance is unknown (infinite).
  const auto cov = pose_covariance(core::Pose::Identity(), two, two);
  EXPECT_TRUE(std::isinf(cov(0, 0)));
}

}  // namespace
}  // namespace wsm::core
