// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Decomposition of an object's surface points into a few shape primitives, as seed 002 plans
// grasps on them (§IV-C: "the surface object model ... is decomposed into a small set of
// primitive shapes such as spheres, cylinders, cones and boxes"): a mug becomes a cylinder for
// its body and a second primitive for its handle.

#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "wsm/grasp/export.h"
#include "wsm/grasp/primitives.h"

namespace wsm::grasp {

struct DecompositionParams {
  std::size_t max_primitives = 4;  ///< >= 1
  /// A point within this of a primitive's surface, or inside it, is explained by it.
  double inlier_distance_m = 0.004;
  /// Unexplained points closer than this are one part still to fit (single linkage); a few
  /// times the spacing of the points (3000-5000 samples on a household object: 3-5 mm).
  double cluster_tolerance_m = 0.01;
  /// A part to fit needs at least max(min_part_points, min_part_fraction × points, fit.min_points)
  /// points; smaller groups stay unexplained (fragments, noise).
  double min_part_fraction = 0.02;
  std::size_t min_part_points = 30;
  /// Refits of each primitive on its inliers only, with the inlier band shrinking from
  /// 3 × the median distance to inlier_distance_m, so that a handle does not inflate a body.
  int robust_iterations = 6;
  /// Each fit sees at most this many of its points, an even stride through them; inliers and
  /// distances are always counted on all. On the YCB meshes and the sim mug (4000 samples)
  /// parts differ by at most 0.3 mm from fits on every point, at a third of the time.
  std::size_t max_fit_points = 1000;
  /// A primitive with more than this fraction of its group deeper inside it than
  /// inlier_distance_m bounds several parts rather than being one (a T's bounding box holds
  /// its post's sides): the group is split instead, when a split is worth it (below).
  double max_interior_fraction = 0.1;
  /// Such a group is cut in two by the plane across one of its box's axes that minimises the
  /// sum of the halves' bounding-box volumes (Huebner, Ruthotto, Kragic 2008, minimum volume
  /// bounding box decomposition for grasping), if that sum is at most this fraction of the
  /// group's box volume.
  double split_volume_ratio = 0.9;
  PrimitiveFitParams fit{};
};

/// One primitive of the decomposition.
struct DecompositionPart {
  /// Its `rms_m` is over the points it explains (`point_indices`), `points` their number.
  Primitive primitive;
  /// Into the input: the points within inlier_distance_m of this part's surface, each given to
  /// the part whose surface is nearest. Ascending.
  std::vector<std::uint32_t> point_indices;
};

enum class DecompositionStatus {
  complete,         ///< no unexplained group is big enough for another part
  primitive_limit,  ///< max_primitives reached with a big enough group still unexplained
};

[[nodiscard]] WSM_GRASP_EXPORT std::string_view to_string(DecompositionStatus status);

struct Decomposition {
  std::vector<DecompositionPart> parts;  ///< in the order fitted: the first from all the points
  std::size_t points = 0;                ///< finite input points
  std::size_t non_finite = 0;            ///< skipped input points
  std::size_t explained = 0;             ///< points within inlier_distance_m of some part's surface
  std::size_t enclosed = 0;  ///< points not explained but inside a part (a handle's root in a body)
  double coverage = 0;       ///< explained / points
  /// rms over all finite points of the distance to the nearest part's surface (unexplained
  /// points included), metres.
  double rms_m = 0;
  DecompositionStatus status = DecompositionStatus::complete;
};

/// Decomposes surface points (e.g. surface_samples of a mesh) into at most max_primitives
/// primitives. Each step takes a group of points (first all of them, then always the largest
/// group left) and fits a box, a cylinder and a sphere to it, each refitted on its own inliers
/// (robust_iterations). The one with the most points on its surface (within
/// inlier_distance_m) less the points deep inside it wins, the box unless another wins by 1 %
/// of the group. If more than max_interior_fraction of the group is deep inside the winner and
/// a minimum-volume cut helps (split_volume_ratio), the group is split in two groups instead.
/// Otherwise the winner is a part, and the group's points neither on nor inside any part so
/// far become new groups by Euclidean linkage (cluster_tolerance_m): a mug's handle is what
/// its body's cylinder leaves outside.
/// Stopping rule: it stops when the largest group left is smaller than the minimum part size
/// above (status complete), or when max_primitives parts exist (status primitive_limit if a
/// big enough group is left); a split needs room for two more parts besides the big groups
/// waiting. A group no primitive can be fitted to (degenerate), or whose best primitive holds
/// fewer points than a part needs, stays unexplained. Non-finite points are skipped.
/// Throws std::invalid_argument naming the value for fewer than fit.min_points finite points,
/// points no primitive fits (all on a line, or at one point), and bad parameters.
/// Deterministic; thread-safe.
[[nodiscard]] WSM_GRASP_EXPORT Decomposition decompose(const std::vector<Eigen::Vector3d>& points,
                                                       const DecompositionParams& params = {});

}  // namespace wsm::grasp
