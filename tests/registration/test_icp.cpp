// SPDX-License-Identifier: BSD-3-Clause
// ICP against analytic motions of a synthetic cloud (three orthogonal planes and a sphere:
// constrained in all six degrees of freedom).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/registration/icp.h"

namespace wsm::registration {
namespace {

core::Cloud corner_and_sphere() {
  core::Cloud c;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      const float a = 0.005f * static_cast<float>(i), b = 0.005f * static_cast<float>(j);
      c.positions.emplace_back(a, b, 0.0f);
      c.positions.emplace_back(a, 0.0f, b);
      c.positions.emplace_back(0.0f, a, b);
    }
  }
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 80; ++j) {
      const double th = M_PI * (i + 0.5) / 40, ph = 2 * M_PI * j / 80;
      c.positions.emplace_back((Eigen::Vector3d(0.15, 0.15, 0.15) +
                                0.05 * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)))
                                   .cast<float>());
    }
  }
  c.width = c.positions.size();
  c.height = 1;
  return c;
}

TEST(Icp, RecoversASmallMotion) {
  const core::Cloud target = corner_and_sphere();
  core::Pose T_true = core::Pose::Identity();
  T_true.rotate(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 2, 3).normalized()));
  T_true.pretranslate(Eigen::Vector3d(0.01, -0.008, 0.012));
  const core::Cloud source = core::transformed(target, T_true.inverse());  // target = T_true · source
  for (IcpMethod m : {IcpMethod::point_to_point, IcpMethod::point_to_plane}) {
    IcpParams p;
    p.method = m;
    p.max_iterations = 60;
    const RegistrationResult r = icp(target, source, core::Pose::Identity(), p);
    EXPECT_EQ(r.status, core::StatusCode::ok) << static_cast<int>(m);
    EXPECT_TRUE(r.converged);
    EXPECT_GT(r.inliers, 1000u);
    if (m == IcpMethod::point_to_plane) {
      EXPECT_LT(core::translation_error_m(r.T_target_source, T_true), 1e-3);
      EXPECT_LT(core::rotation_error_rad(r.T_target_source, T_true), 1e-3);
      EXPECT_LT(r.rmse_m, 1e-3);
    } else {
      // Point-to-point slides slowly along the planes (the classic weakness; measured: 5.7 mm,
      // 1.2° left of 17 mm, 2.9°): better than the start, not exact.
      EXPECT_LT(core::translation_error_m(r.T_target_source, T_true), 0.01);
      EXPECT_LT(core::rotation_error_rad(r.T_target_source, T_true), 0.03);
    }
  }
}

TEST(Icp, IdenticalAndEmptyClouds) {
  const core::Cloud c = corner_and_sphere();
  const RegistrationResult same = icp(c, c);
  EXPECT_EQ(same.status, core::StatusCode::ok);
  EXPECT_LT(core::translation_error_m(same.T_target_source, core::Pose::Identity()), 1e-6);
  EXPECT_EQ(icp(c, core::Cloud{}).status, core::StatusCode::too_few_points);
  EXPECT_EQ(icp(core::Cloud{}, c).status, core::StatusCode::too_few_points);
  // No overlap: the clouds 1 m apart, nothing within the correspondence distance.
  core::Pose far = core::Pose::Identity();
  far.pretranslate(Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(icp(c, core::transformed(c, far)).status, core::StatusCode::too_few_points);
}

TEST(Icp, NonFinitePointsAreSkipped) {
  const core::Cloud target = corner_and_sphere();
  core::Pose T_true = core::Pose::Identity();
  T_true.rotate(Eigen::AngleAxisd(0.03, Eigen::Vector3d(0, 1, 1).normalized()));
  T_true.pretranslate(Eigen::Vector3d(-0.006, 0.01, 0.004));
  core::Cloud source = core::transformed(target, T_true.inverse());
  core::Cloud holed = target;
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < source.size(); i += 7) source.positions[i].x() = (i % 2 == 0) ? nan : inf;
  for (std::size_t i = 3; i < holed.size(); i += 11) holed.positions[i].z() = (i % 2 == 0) ? -inf : nan;
  const RegistrationResult r = icp(holed, source);
  EXPECT_EQ(r.status, core::StatusCode::ok);
  EXPECT_LT(core::translation_error_m(r.T_target_source, T_true), 1e-3);
  EXPECT_LT(core::rotation_error_rad(r.T_target_source, T_true), 1e-3);
  // All points non-finite: too few.
  core::Cloud none = target;
  for (auto& p : none.positions) p.y() = nan;
  EXPECT_EQ(icp(target, none).status, core::StatusCode::too_few_points);
  // Bad parameters throw.
  IcpParams bad;
  bad.max_correspondence_m = 0;
  EXPECT_THROW(icp(target, source, core::Pose::Identity(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::registration
