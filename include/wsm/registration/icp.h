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
  /// rejected too; 0 disables. Seed 002 §IV-A uses 2: on 7-Scenes pairs (Kinect) that doubled
  /// the error at small gaps and cut ICP's success at a gap of 10 frames from 90 % to 67 %; with
  /// none, ICP started at the true pose of simulated RGB-D views drifted 6-12 mm (pairs across
  /// occlusion edges). 3 keeps both: 0.9-1.6 mm there, and 7-Scenes within 10 % of none.
  double reject_factor = 3.0;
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
