// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Bounding volumes of unknown objects on a table, the fast path of grasp planning for clusters
// that are in no database: seed 002 §IV-B coarsens the obstacle points "with bounding volumes
// (such as boxes, cylinders, etc.) as an approximation". A sensor sees such a cluster from one
// side, so the volumes are upright (objects stand on the table), reach down to the table, and
// hold every point; the choice among them is scored on the points that were seen.

#include <Eigen/Core>
#include <vector>

#include "wsm/core/plane.h"
#include "wsm/grasp/export.h"
#include "wsm/grasp/primitives.h"

namespace wsm::grasp {

struct ClusterVolumeParams {
  std::size_t min_points = 10;  ///< fewer finite points: std::invalid_argument
  /// Points within this of the cluster's top are its top face; the cylinder's circle is fitted
  /// to the others (the visible arc of its side), which the top's interior would pull inward.
  double top_band_m = 0.01;
  int circle_iterations = 10;  ///< Gauss-Newton steps of the circle and sphere fits
  /// The circle and sphere fits see at most this many points, an even stride through them
  /// (centre and radius settle long before); containment and scores use every point.
  std::size_t max_fit_points = 2000;
  /// A cylinder or sphere must score below this fraction of the box's error to be chosen: the
  /// box is the safe volume when the shapes fit alike (as in fit_primitives).
  double box_preference = 0.9;
};

/// The upright bounding volumes of one cluster, best first.
struct ClusterVolume {
  /// Candidates in the points' frame, best first: always the box; the cylinder and the sphere
  /// when their fits exist (not for a footprint without area). Each `rms_m` is the score: the
  /// rms distance of the visible points to that volume's surface (every point is inside or on
  /// it, so this says how closely it wraps what was seen); `points` is the finite points used.
  /// Box: x and y along the footprint's minimum-area rectangle (among rectangles within 10 % of
  /// that area, the one whose sides the visible walls lie closest to: a box seen from one side
  /// shows an L of two walls, fitted as well by a rectangle along the L's diagonal), z along
  /// the table normal, from the table (or the lowest point, if below it) to the highest point.
  /// Cylinder: axis along the table normal over the same height, centre from a circle fitted to the
  /// side points, radius reaching the farthest point. Sphere: centre from a fit to all points,
  /// radius reaching the farthest point.
  std::vector<Primitive> volumes;
  /// surfaces[k]: volumes[k]'s shape with the same axes, placed on the surface that was seen
  /// instead of around every point, which is where grasps belong. Holding every point grows a
  /// volume by the sensor noise's extremes, about 3.5σ per side for a few thousand points (a
  /// 68 mm can under 1 mm noise gets a 75 mm cylinder). The cylinder's surface has the fitted
  /// circle's radius, the sphere's the fitted radius, the box's seen sides lie at the median
  /// of the wall points near them, and a side no wall shows moves in by the noise σ estimated
  /// from the walls' spread (the few points at a wall's end bound it, which noise pushes out
  /// less). The top is the median height of a seen top face, or the highest point less σ
  /// when the view shows none. Bottoms stay on the table. `rms_m` is the visible points' rms
  /// distance to that surface. On simulated one-sided views under 1 mm noise their sizes are
  /// within 1.4 mm of the truth, the volumes' 3-9 mm over it (tests/grasp).
  std::vector<Primitive> surfaces;
  double height_m = 0;         ///< the highest point above the table
  std::size_t non_finite = 0;  ///< points skipped for a NaN or infinite coordinate

  [[nodiscard]] const Primitive& best() const { return volumes.front(); }
  [[nodiscard]] const Primitive& best_surface() const { return surfaces.front(); }
};

/// Fits the upright box, cylinder and sphere that hold `points` (a cluster standing on `table`,
/// same frame; the table's normal must point up, towards the objects — planes extracted by wsm
/// face the sensor, which looks down on the table) and orders them by the score above, the box
/// first unless another scores below box_preference of its error. Non-finite points are
/// skipped. Throws std::invalid_argument naming the value for: a table normal that is zero or
/// not finite, a non-finite offset, fewer than min_points finite points, points whose median
/// lies below the table (the normal points away from them) or that do not rise above it, and
/// bad parameters. O(n log n) for the footprint's hull; thread-safe (no shared state).
[[nodiscard]] WSM_GRASP_EXPORT ClusterVolume
fit_cluster_volume(const std::vector<Eigen::Vector3d>& points, const core::Plane& table,
                   const ClusterVolumeParams& params = {});

}  // namespace wsm::grasp
