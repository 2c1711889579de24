// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Shape primitives fitted to surface points: the oriented box, cylinder and sphere that seed
// 002 decomposes objects into for grasp planning (§IV-C: "the surface object model ... is
// decomposed into a small set of primitive shapes such as spheres, cylinders, cones and
// boxes") and approximates unknown obstacles by (§IV-B: "bounding volumes (such as boxes,
// cylinders, etc.)").

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/grasp/export.h"

namespace wsm::grasp {

enum class PrimitiveType { box, cylinder, sphere };

[[nodiscard]] WSM_GRASP_EXPORT std::string_view to_string(PrimitiveType type);

/// A fitted primitive. Its frame: the centre, and for a box its three edge directions; for a
/// cylinder z along the axis. `size` is the full extent along the frame's axes: box (x, y, z)
/// edges, cylinder (2r, 2r, height), sphere (2r, 2r, 2r).
struct Primitive {
  PrimitiveType type = PrimitiveType::box;
  core::Pose T_frame_primitive = core::Pose::Identity();  ///< in the frame of the input points
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// The fit error: rms distance of the points to the primitive's surface, metres.
  double rms_m = 0;
  std::size_t points = 0;  ///< finite points used
};

struct PrimitiveFitParams {
  std::size_t min_points = 20;  ///< fewer finite points: std::invalid_argument
  /// A face, cap or the sphere is placed at the mean of the points within this band of the
  /// extreme point along its direction (not at the extreme, which noise pushes outward).
  double surface_band_m = 0.006;
  int refine_iterations = 30;   ///< Gauss-Newton steps of the cylinder and sphere fits
};

/// The oriented box of the points: axes from their principal directions, each face at the
/// mean of the points near it. Throws std::invalid_argument for too few finite points or
/// points that span no volume and no plane (all on a line).
[[nodiscard]] WSM_GRASP_EXPORT Primitive fit_box(const std::vector<Eigen::Vector3d>& points,
                                                 const PrimitiveFitParams& params = {});
/// The cylinder: for each principal direction as the starting axis, a circle fit across it
/// (algebraic, then geometric Gauss-Newton over axis, centre and radius on the side points),
/// the caps from the points near the extremes; the start with the least error wins.
[[nodiscard]] WSM_GRASP_EXPORT Primitive fit_cylinder(const std::vector<Eigen::Vector3d>& points,
                                                      const PrimitiveFitParams& params = {});
/// The sphere: algebraic fit, then geometric Gauss-Newton.
[[nodiscard]] WSM_GRASP_EXPORT Primitive fit_sphere(const std::vector<Eigen::Vector3d>& points,
                                                    const PrimitiveFitParams& params = {});

/// All three, best first by fit error (a sphere or cylinder must beat the box by 10 %: the
/// box is the safe bounding volume when the shapes fit alike).
[[nodiscard]] WSM_GRASP_EXPORT std::vector<Primitive> fit_primitives(const std::vector<Eigen::Vector3d>& points,
                                                                     const PrimitiveFitParams& params = {});

/// Distance of a point (same frame as the primitive) to the primitive's surface, metres.
[[nodiscard]] WSM_GRASP_EXPORT double surface_distance(const Primitive& primitive, const Eigen::Vector3d& p);
/// The same distance, negative inside the primitive's volume (for containment: a bounding
/// volume, or a part of a decomposition that another part's root reaches into).
[[nodiscard]] WSM_GRASP_EXPORT double signed_distance(const Primitive& primitive, const Eigen::Vector3d& p);
/// The primitive's extent along direction `d` (same frame as the primitive; normalised here):
/// the distance between its two supporting planes normal to d — what jaws closing along d
/// must open to clear it. 0 for a zero or non-finite d.
[[nodiscard]] WSM_GRASP_EXPORT double extent_along(const Primitive& primitive, const Eigen::Vector3d& d);

}  // namespace wsm::grasp
