// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// ICP baselines (issue 7): point-to-point and point-to-plane, with a kd-tree over the target,
// correspondence rejection by distance and convergence on the pose increment.

#include <Eigen/Core>
#include <cstdint>

#include "wsm/core/cloud.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/registration/export.h"
#include "wsm/registration/result.h"

namespace wsm::registration {

enum class IcpMethod { point_to_point, point_to_plane };

struct IcpParams {
  IcpMethod method = IcpMethod::point_to_plane;
  int max_iterations = 30;
  double max_correspondence_m = 0.05;   ///< pairs farther apart are rejected
  /// Pairs farther apart than this × the mean distance of the pairs within the bound are
  /// rejected too (seed 002 §IV-A uses 2); 0 disables.
  double reject_factor = 2.0;
  double translation_tolerance_m = 1e-4;  ///< converged when an iteration moves less than this
  double rotation_tolerance_rad = 1e-4;  ///< and turns less than this
  std::size_t max_source_points = 5000; ///< an even subsample of the source's finite points
  /// An even subsample of the target's finite points. Point-to-plane needs no dense target: a
  /// VGA view's 300 k points cost normals and a kd-tree for no gain in accuracy.
  std::size_t max_target_points = 40000;
  /// The target's normals, when it has none: from the organized neighbourhood of each sampled
  /// point (organized clouds), else from this many nearest sampled neighbours.
  int normal_neighbours = 12;
};

/// Aligns `source` to `target` starting from `initial` (T_target_source). Status
/// `too_few_points` when either cloud has fewer than 10 finite points (with normals, for
/// point-to-plane) or fewer than 6 pairs survive; `not_converged` at the iteration limit or when
/// the pairs stop constraining the pose; `ok` otherwise. Throws std::invalid_argument for
/// inconsistent clouds or bad parameters.
[[nodiscard]] WSM_REGISTRATION_EXPORT RegistrationResult icp(const core::Cloud& target, const core::Cloud& source,
                                                             const core::Pose& initial = core::Pose::Identity(),
                                                             const IcpParams& params = {});

}  // namespace wsm::registration
