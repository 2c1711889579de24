// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// ICP baselines (issue 7): point-to-point and point-to-plane, with a kd-tree over the target,
// correspondence rejection by distance and convergence on the pose increment. Work in progress.

#include <Eigen/Core>
#include <cstdint>

#include "wsm/core/cloud.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/registration/export.h"

namespace wsm::registration {

enum class IcpMethod { point_to_point, point_to_plane };

struct IcpParams {
  IcpMethod method = IcpMethod::point_to_plane;
  int max_iterations = 30;
  double max_correspondence_m = 0.05;   ///< pairs farther apart are rejected
  double translation_tolerance_m = 1e-5;
  double rotation_tolerance_rad = 1e-5;
  std::size_t max_source_points = 5000; ///< an even subsample of the source's finite points
  int normal_neighbours = 12;           ///< for the target's normals when it has none
};

/// What a registration found: T_target_source maps source coordinates into the target's.
struct RegistrationResult {
  core::StatusCode status = core::StatusCode::not_found;
  core::Pose T_target_source = core::Pose::Identity();
  std::size_t inliers = 0;
  double rmse_m = 0;
  bool converged = false;
  int iterations = 0;
  /// Covariance of the pose increment (rotation vector, then translation) at the result.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double ms = 0;
};

/// Aligns `source` to `target` starting from `initial` (T_target_source). Status
/// `too_few_points` when either cloud has fewer than 10 finite points or fewer than 6 pairs
/// survive; `ok` otherwise (see `converged`).
[[nodiscard]] WSM_REGISTRATION_EXPORT RegistrationResult icp(const core::Cloud& target, const core::Cloud& source,
                                                             const core::Pose& initial = core::Pose::Identity(),
                                                             const IcpParams& params = {});

}  // namespace wsm::registration
