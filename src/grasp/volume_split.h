// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The cut of a point group into two that minimises the sum of the halves' bounding-box volumes
// (Huebner, Ruthotto, Kragic 2008, "Minimum volume bounding box decomposition for shape
// approximation in robot grasping"), private to grasp's decomposition: it separates the parts
// of an object that one bounding primitive would swallow whole (a T's post and bar).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace wsm::grasp::detail {

struct VolumeSplit {
  std::vector<std::uint32_t> low, high;  ///< the two halves, indices into the points, ascending
  double volume_ratio = 1;               ///< (V_low + V_high) / V of the whole group
  bool valid = false;                    ///< false when no cut leaves min_points on both sides
};

/// Tries every cut across each column of `axes` (orthonormal) between two consecutive points
/// along it, exactly: the points are sorted along the axis and the halves' boxes (aligned with
/// `axes`) come from prefix and suffix extremes, O(n log n) per axis. Extents below
/// `min_extent_m` count as min_extent_m, so that slicing off a flat face (volume 0) gains
/// nothing. Both halves keep at least `min_points`.
[[nodiscard]] VolumeSplit min_volume_split(const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<std::uint32_t>& group,
                                           const Eigen::Matrix3d& axes, std::size_t min_points,
                                           double min_extent_m);

}  // namespace wsm::grasp::detail
