// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Forward and inverse kinematics of the TCP, on a KDL chain built from the model (seed 000
// §4.4: the planner's goal configurations are inverse kinematics solutions at access poses).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string_view>

#include "wsm/core/pose.h"
#include "wsm/robot/export.h"
#include "wsm/robot/robot_model.h"

namespace wsm::robot {

struct IkParams {
  /// Random starts (uniform within the limits) after the start from q_seed.
  int restarts = 30;
  double position_tolerance_m = 1e-4;    ///< accepted TCP position error
  double rotation_tolerance_rad = 1e-3;  ///< accepted TCP rotation error
  int max_iterations = 300;              ///< Levenberg-Marquardt iterations per start
  /// Solutions collected before the nearest to q_seed is returned; the start from q_seed
  /// ends the search at once when it succeeds.
  int max_solutions = 4;
  std::uint64_t seed = 1;  ///< the random starts' generator (std::mt19937_64), per call
};

enum class IkStatus {
  ok,           ///< q reaches the pose within tolerance and within the joint limits
  unreachable,  ///< no start converged to the pose
  invalid,      ///< some start reached the pose, but only outside the joint limits
};

/// "ok", "unreachable", "invalid".
[[nodiscard]] WSM_ROBOT_EXPORT std::string_view to_string(IkStatus status);

struct IkResult {
  IkStatus status = IkStatus::unreachable;
  /// The accepted solution nearest q_seed (ok); otherwise the best attempt's configuration
  /// (invalid: reaches the pose out of limits; unreachable: the start that came closest).
  Eigen::VectorXd q;
  double position_error_m = 0;    ///< of q, by forward kinematics
  double rotation_error_rad = 0;  ///< of q, by forward kinematics
  int attempts = 0;               ///< starts run (1 + random restarts used)
  int solutions = 0;              ///< accepted solutions found among them
};

/// Kinematics of a RobotModel's chain base → TCP. IK is KDL's Levenberg-Marquardt solver
/// (KDL::ChainIkSolverPos_LMA, weights 1 on position and 0.1 m/rad on rotation) from q_seed
/// and then from random starts; revolute joints are wrapped by 2π into their limits where
/// possible, and a solution counts only within the limits and tolerances, checked by forward
/// kinematics.
///
/// Not thread-safe: solve() reuses the KDL solver's buffers (the solver is made at the first
/// solve and again when max_iterations or the tolerances change). Construction is cheap
/// (about 2 µs: the model is shared), so make one per thread. tcp_pose() is const and safe.
class WSM_ROBOT_EXPORT Kinematics {
 public:
  explicit Kinematics(const RobotModel& model);
  ~Kinematics();
  Kinematics(Kinematics&&) noexcept;
  Kinematics& operator=(Kinematics&&) noexcept;
  Kinematics(const Kinematics&) = delete;
  Kinematics& operator=(const Kinematics&) = delete;

  [[nodiscard]] const RobotModel& model() const;

  /// T_base_tcp (RobotModel::tcp_pose). Throws std::invalid_argument for a q that does not have
  /// dof() finite entries.
  [[nodiscard]] core::Pose tcp_pose(const Eigen::VectorXd& q) const;

  /// A configuration with tcp_pose(q) ≈ T_base_tcp. q_seed is clamped into the limits for the
  /// first start. Throws std::invalid_argument for a non-rigid or non-finite pose, a q_seed
  /// that does not have dof() finite entries, or params out of range (restarts < 0,
  /// tolerances ≤ 0, max_iterations < 1, max_solutions < 1). Deterministic: the same
  /// inputs give the same result.
  [[nodiscard]] IkResult solve(const core::Pose& T_base_tcp, const Eigen::VectorXd& q_seed,
                               const IkParams& params = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wsm::robot
