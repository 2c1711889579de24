// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Shared by the robot tests: the robots of ../shared/data, pose comparison, random configurations.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/test_support.h"
#include "wsm/core/pose.h"
#include "wsm/robot/robot_model.h"

namespace wsm::robot::robot_test {

inline constexpr const char* kPandaUrdf =
    "robot_franka_panda/drake_models/urdf/panda_arm_hand.urdf";
inline constexpr const char* kIiwaSpheresUrdf =
    "robot_kuka_iiwa14/urdf/iiwa14_spheres_collision.urdf";
inline constexpr const char* kIiwaPrimitiveUrdf =
    "robot_kuka_iiwa14/urdf/iiwa14_primitive_collision.urdf";

/// Pose error as translation plus angle, with both poses in the message.
inline testing::AssertionResult pose_near(const core::Pose& actual, const core::Pose& expected,
                                          double tol_m, double tol_rad) {
  // The angle by atan2 of the relative rotation's sine and cosine parts: exact near 0, where
  // acos of the trace loses half the digits.
  const Eigen::Matrix3d R = actual.linear().transpose() * expected.linear();
  const Eigen::Vector3d s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double dr = std::atan2(0.5 * s.norm(), 0.5 * (R.trace() - 1));
  const double dt = (actual.translation() - expected.translation()).norm();
  if (dt <= tol_m && dr <= tol_rad) return testing::AssertionSuccess();
  return testing::AssertionFailure()
         << "translation error " << dt << " m (tol " << tol_m << "), rotation error " << dr
         << " rad (tol " << tol_rad << ")\nactual:\n"
         << actual.matrix() << "\nexpected:\n"
         << expected.matrix();
}

/// A configuration drawn uniformly within the model's limits.
inline Eigen::VectorXd random_q(const RobotModel& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i)
    q[i] = model.lower()[i] + unit(rng) * (model.upper()[i] - model.lower()[i]);
  return q;
}

}  // namespace wsm::robot::robot_test
