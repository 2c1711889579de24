// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/plane.h"
#include "wsm/core/status.h"
#include "wsm/planes/export.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/planes/plane_statistics.h"

namespace wsm::planes {

/// A bounded plane kept in the workspace model across views (seed 001 §III).
struct TrackedPlane {
  core::Plane plane;  ///< with bounds, in the model's frame
  PlaneStatistics statistics;
  double rmse_m = 0;
  int views = 1;      ///< views that contributed points
  int last_view = 0;  ///< the latest of them
  int first_view = 0; ///< the view it was first extracted in
};

/// A tracked plane from a plane extracted in `view`.
[[nodiscard]] WSM_PLANES_EXPORT TrackedPlane track_plane(const core::Cloud& cloud, const ExtractedPlane& plane,
                                                         int view = 0);

struct PlaneUpdateParams {
  PlaneExtractionParams extraction{};  ///< τ, σ, components; and for the planes new in this view
  /// A piece of the new view joins a tracked plane when its hull comes within this distance of
  /// the plane's hull (so a coplanar table elsewhere stays a plane of its own).
  double attach_distance_m = 0.10;
  int view = 1;  ///< the index of the new view, recorded in the planes it touches
};

struct PlaneUpdate {
  std::vector<TrackedPlane> planes;  ///< the existing planes, refined or unchanged, then the new ones
  std::vector<std::vector<std::uint32_t>> inliers;  ///< this view's points of each plane, parallel to planes
  std::size_t refined = 0;  ///< existing planes that received points
  std::size_t added = 0;    ///< new planes
  core::StatusCode status = core::StatusCode::ok;  ///< too_few_points for a view without 3 finite points
};

/// Incremental update (seed 001 §III): a new view, registered into the planes' frame, refines
/// the planes it sees and extends their bounds; its other points may form new planes. For each
/// tracked plane, the view's unclaimed points within τ (eq. 1) whose normal, when `normals` is
/// given, satisfies eq. (2) are split into connected pieces; a piece of at least
/// min_component_inliers points whose hull comes within attach_distance_m of the plane's hull
/// joins it: its statistics are merged, the plane refitted, and the bounds recomputed from the
/// old hull and the new points. The unclaimed rest goes to extract_planes. `normals` is empty
/// or one per point. Throws std::invalid_argument as extract_planes does.
[[nodiscard]] WSM_PLANES_EXPORT PlaneUpdate update_planes(std::span<const TrackedPlane> planes,
                                                          const core::Cloud& view,
                                                          std::span<const Eigen::Vector3f> normals,
                                                          const PlaneUpdateParams& params = {});

}  // namespace wsm::planes
