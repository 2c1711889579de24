// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "wsm/core/cloud.h"
#include "wsm/core/plane.h"
#include "wsm/planes/export.h"

namespace wsm::planes {

/// Least-squares statistics of a plane's points, mergeable across views: count, mean (double)
/// and scatter about the mean, combined with the pairwise update of Chan, Golub and LeVeque, so
/// that a plane refined view after view is the plane fitted to all its points at once — and
/// stays precise far from the origin.
struct WSM_PLANES_EXPORT PlaneStatistics {
  double count = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();

  /// Statistics of `cloud.positions[indices]` (non-finite points skipped).
  [[nodiscard]] static PlaneStatistics of(const core::Cloud& cloud, std::span<const std::uint32_t> indices);
  void merge(const PlaneStatistics& other);
  /// The least-squares plane (normal towards `viewpoint`) and its RMSE; false for fewer than 3
  /// points or collinear ones.
  bool fit(const Eigen::Vector3d& viewpoint, core::Plane& plane, double& rmse_m) const;
  /// The in-plane direction of largest spread (the bounds' major axis).
  [[nodiscard]] Eigen::Vector3d major_axis() const;
};

}  // namespace wsm::planes
