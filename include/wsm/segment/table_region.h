// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wsm/core/plane.h"
#include "wsm/planes/plane_frame.h"
#include "wsm/segment/export.h"

namespace wsm::segment {

/// The space above a bounded table: where objects standing on it can be (seed 003 §IV-A). A
/// point is in the region when its height above the table plane (along the normal, which faces
/// the sensor, i.e. up) is within [min_height, max_height] and its projection falls inside the
/// table's hull polygon grown by `margin_m`.
class WSM_SEGMENT_EXPORT TableRegion {
 public:
  /// Throws std::invalid_argument when the plane has no bounds with a hull of 3 or more
  /// vertices, or the heights are not min ≤ max, or margin is negative.
  TableRegion(const core::Plane& table, double min_height_m, double max_height_m, double margin_m = 0.0);

  [[nodiscard]] double height(const Eigen::Vector3d& p) const { return table_.signed_distance(p); }
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const;
  [[nodiscard]] const core::Plane& table() const { return table_; }

 private:
  core::Plane table_;
  planes::PlaneFrame frame_;
  std::vector<Eigen::Vector2d> hull_;     ///< counter-clockwise, in frame_
  std::vector<Eigen::Vector3d> edges_;    ///< per hull edge: inward normal (x, y) and offset z, margin applied
  Eigen::Vector2d lo_, hi_;               ///< the grown hull's bounding box, a cheap first test
  double min_height_, max_height_;
};

}  // namespace wsm::segment
