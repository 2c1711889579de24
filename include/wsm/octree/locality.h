// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <span>

#include "wsm/octree/build.h"
#include "wsm/octree/export.h"

namespace wsm::octree {

/// The heuristic radius of the target's locality sphere (seed 000 §3.4: "computed considering
/// the population of the obstacles surrounding the target", about 40 cm there). Of the obstacle
/// points within `max_radius_m` of the centre and outside the target itself (farther than
/// `target_radius_m`), take the distance d_q within which the share `quantile` of them lie:
/// the nearer neighbours a gripper must get past. The radius is d_q + `clearance_m` (room for
/// the gripper beyond them), clamped to [min_radius_m, max_radius_m]; min_radius_m when no
/// obstacle is that near.
struct LocalityParams {
  double target_radius_m = 0.06;
  double min_radius_m = 0.25;
  double max_radius_m = 0.6;
  double quantile = 0.5;
  double clearance_m = 0.15;
};

/// Throws std::invalid_argument for a non-finite centre or inconsistent parameters.
[[nodiscard]] WSM_OCTREE_EXPORT LocalitySphere estimate_locality_sphere(const Eigen::Vector3d& centre,
                                                                        std::span<const Eigen::Vector3f> obstacle_points,
                                                                        const LocalityParams& params = {});

}  // namespace wsm::octree
