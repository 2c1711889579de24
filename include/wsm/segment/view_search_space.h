// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>

#include "wsm/core/pinhole_camera.h"
#include "wsm/core/plane.h"
#include "wsm/core/pose.h"
#include "wsm/core/status.h"
#include "wsm/segment/export.h"
#include "wsm/segment/table_scene.h"

namespace wsm::segment {

/// View parameters of a camera relative to an object (seed 003 §IV-B.1: "a sphere with a
/// radius r at a pose described by 3 angles, the longitude α, latitude β and camera roll γ").
/// Object frame: the object stands on its z = 0 plane, +z up, origin at its bottom centre. The
/// camera sits at r·(cos β cos α, cos β sin α, sin β) and looks at the origin; γ turns it about
/// its optical axis (+z, OpenCV axes x right, y down). γ = 0 when the object's +z projects to
/// image up (camera −y); after a roll γ it points along (−sin γ, −cos γ) in pixel axes. At the
/// poles (β = ±π/2) "up" is the limit along the meridian α: the direction (−sin β cos α,
/// −sin β sin α, cos β), tangent to the sphere towards +z, which is defined for every β.
struct ViewParams {
  double lon_rad = 0;   ///< α, in [−π, π)
  double lat_rad = 0;   ///< β, in [−π/2, π/2]
  double roll_rad = 0;  ///< γ, in [−π, π)
  double r_m = 0;       ///< distance from the object origin to the camera centre
};

/// A box of view parameters ⟨α_min, α_max, β_min, β_max, γ_min, γ_max, r_min, r_max⟩, the search
/// space of CAD matching (seed 003 §IV-B.1). Longitude and roll are angles on a circle: a range
/// starts in [−π, π] and may run past π when it wraps (e.g. [3.0, 3.5] holds −3.1); the full
/// circle is [−π, π]. The defaults are an invalid, empty range.
struct WSM_SEGMENT_EXPORT ViewRange {
  double lon_min_rad = 0, lon_max_rad = 0;
  double lat_min_rad = 0, lat_max_rad = 0;
  double roll_min_rad = 0, roll_max_rad = 0;
  double r_min_m = 0, r_max_m = 0;

  /// True when every view of `other` is a view of this range (angles compared on the circle),
  /// within `tolerance` (radians and metres). False when either range is not valid().
  [[nodiscard]] bool contains(const ViewRange& other, double tolerance = 1e-9) const;
  /// All finite; lon_min and roll_min in [−π, π], each circular range at most 2π wide;
  /// −π/2 ≤ lat_min ≤ lat_max ≤ π/2; 0 ≤ r_min ≤ r_max and r_max > 0.
  [[nodiscard]] bool valid() const;
};

/// T_object_camera of the view (α, β, γ, r): the camera's pose in the object frame, OpenCV axes,
/// looking at the object origin (see ViewParams). Throws std::invalid_argument for non-finite
/// values, r ≤ 0 or |β| > π/2.
[[nodiscard]] WSM_SEGMENT_EXPORT core::Pose camera_from_view(double lon_rad, double lat_rad,
                                                             double roll_rad, double r_m);

/// The inverse of camera_from_view. α, β and r come from the camera's position; γ from the
/// camera turned by the smallest rotation that makes it look at the origin (the identity when it
/// already does), so a camera panned or tilted off the object keeps its roll. A camera exactly
/// over a pole has α = 0 and the roll that reproduces its pose. Throws std::invalid_argument
/// for a pose that is not rigid and finite, or a camera at the origin.
[[nodiscard]] WSM_SEGMENT_EXPORT ViewParams view_from_camera(const core::Pose& T_object_camera);

struct ViewSearchParams {
  /// The object stands on the table with its +z along the table normal (seed 003 §IV-B.2: the
  /// CAD models are upright, so only the rotation about the normal is free). False: any
  /// orientation (latitude and roll ranges full, the origin anywhere in the box).
  bool upright = true;
  /// Error of the table normal (and of the object's uprightness): widens latitude and roll.
  double tilt_tolerance_rad = 0.0873;  // 5°
  double position_margin_m = 0.01;  ///< grows the cluster's box (its points' noise, the baseline)
  double roi_margin_px = 8;         ///< grows the projected image region
  double min_distance_m = 0.05;     ///< r_min is at least this
};

/// The search space of one cluster for CAD matching (seed 003 §IV-B.1).
struct ViewSearchSpace {
  Roi roi{};  ///< image region of the cluster's box; empty unless status is ok
  ViewRange views{};
  /// Uncertainty of the cluster's pose (seed 003 §IV-B: "6 × 6 diagonal matrix"), camera frame,
  /// order (x, y, z, rx, ry, rz), rotation as a small rotation vector. Diagonal in the box frame:
  /// position variances (half extent + position margin)², rotations tilt² about the two
  /// horizontal axes and π² about the normal (upright), else π² about every axis.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d centre_camera = Eigen::Vector3d::Zero();  ///< the box centre, camera frame
  /// ok; not_found when the box is behind the camera's near plane, projects entirely outside
  /// the image, or the camera lies on the table at the object's footprint (views undefined).
  core::StatusCode status = core::StatusCode::not_found;
};

/// From a 3D cluster on the table to the search space of CAD matching (seed 003 §IV-B.1): the
/// cluster's centre and extents become a pose covariance, propagated to the camera frame, to a
/// box of view parameters and to an image region. Steps:
/// 1. the object origin lies on the table under the box (upright): candidates are the footprint's
///    corners, its centre and its point nearest the camera, projected on `table` (not upright:
///    the box's corners, centre and nearest point). The nearest point gives the exact r_min and
///    |β|max, a corner r_max;
/// 2. for each candidate the view of the camera from it (view_from_camera, object +z = table
///    normal): r over candidates ± position_margin_m, r_min ≥ min_distance_m; β ± tilt; γ over
///    candidates (on the circle) ± asin(sin tilt / cos β), full when the camera is within the
///    tilt of the normal or above the footprint; α is the full circle (the yaw is unknown);
/// 3. the RoI: the box grown by position_margin_m, clipped at the camera's near plane, projected;
///    its bounding rectangle grown by roi_margin_px and clipped to the image.
/// `table` is in the cloud frame, normal up; T_camera_cloud maps the cloud frame to the camera's.
/// Throws std::invalid_argument for negative or NaN params, a non-finite box or table, a pose
/// that is not rigid, or a camera that fails validate(). Thread-safe (a pure function).
[[nodiscard]] WSM_SEGMENT_EXPORT ViewSearchSpace view_search_space(
    const ObjectCluster& cluster, const core::Plane& table, const core::Pose& T_camera_cloud,
    const core::PinholeCamera& camera, const ViewSearchParams& params = {});

}  // namespace wsm::segment
