// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/planes/plane_bounds.h"

#include "plane_grid.h"

namespace wsm::planes {

namespace {

// A frame on the plane anchored at a point of the set (near the data: precision far away).
template <typename Get>
PlaneFrame frame_near(const core::Plane& plane, std::size_t n, Get get) {
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = get(i);
    if (p.allFinite()) return {plane, p};
  }
  return {plane, plane.project(Eigen::Vector3d::Zero())};
}

}  // namespace

core::PlaneBounds plane_bounds(const core::Plane& plane, std::span<const Eigen::Vector3d> points) {
  return plane_bounds(plane, points, Eigen::Vector3d::Zero());
}

core::PlaneBounds plane_bounds(const core::Plane& plane, std::span<const Eigen::Vector3d> points,
                               const Eigen::Vector3d& major_axis) {
  const PlaneFrame frame = frame_near(plane, points.size(), [&](std::size_t i) { return points[i]; });
  const detail::PlaneGrid grid(frame, points, 0.0);
  return grid.bounds(nullptr, 0, {major_axis.dot(frame.u), major_axis.dot(frame.v)});
}

core::PlaneBounds plane_bounds(const core::Plane& plane, const core::Cloud& cloud,
                               std::span<const std::uint32_t> inliers) {
  const PlaneFrame frame = frame_near(plane, inliers.size(), [&](std::size_t i) -> Eigen::Vector3d {
    if (inliers[i] >= cloud.size()) return Eigen::Vector3d::Constant(NAN);
    return cloud.positions[inliers[i]].cast<double>();
  });
  const detail::PlaneGrid grid(frame, cloud, inliers, 0.0);
  return grid.bounds();
}

}  // namespace wsm::planes
