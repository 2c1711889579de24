// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Normals of organized clouds from the 8-neighbourhood (seed 001 Fig. 2). In core because
// planes (RANSAC support), features (keypoint normals) and recognize all need them.

#include <Eigen/Core>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/export.h"

namespace wsm::core {

struct OrganizedNormalParams {
  int step_px = 2;                  ///< neighbour distance in pixels (1 = the 8-neighbourhood)
  /// A neighbour farther (in 3D) than this × range × step_px from the point is across a depth
  /// jump, on another surface.
  double max_depth_jump_ratio = 0.04;
  int threads = 0;  ///< organized_normals: 0 = one per hardware thread; the same normals at any count
};

/// Per-point normals of an organized cloud from the triangle fan of its 8 neighbours (seed 001
/// Fig. 2): the normalised sum of the unit normals of the triangles (X, N_k, N_k+1)
/// around X, with neighbours across a depth jump left out. Normals face the sensor (T_cloud_sensor's origin).
/// Points without two adjacent valid neighbours get NaN normals. Throws std::invalid_argument
/// for an unorganized cloud or step_px < 1.
[[nodiscard]] WSM_CORE_EXPORT std::vector<Eigen::Vector3f> organized_normals(
    const core::Cloud& cloud, const OrganizedNormalParams& params = {});

/// The normal of one point (u, v) of an organized cloud, as organized_normals computes it; NaN
/// when the point or its neighbourhood is invalid. Used to give normals to sampled points only.
[[nodiscard]] WSM_CORE_EXPORT Eigen::Vector3f organized_normal(const core::Cloud& cloud, int u, int v,
                                                                 const OrganizedNormalParams& params = {});

}  // namespace wsm::core
