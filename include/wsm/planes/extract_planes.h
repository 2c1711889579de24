// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/plane.h"
#include "wsm/core/status.h"
#include "wsm/planes/export.h"
#include "wsm/planes/normals.h"

namespace wsm::planes {

/// A least-squares plane through points, computed in a frame centred on their centroid (in
/// double precision), so clouds kilometres from the origin keep millimetre precision (the
/// failure of PCL issue #3041).
struct PlaneFit {
  core::Plane plane;
  double rmse_m = 0;
  core::StatusCode status = core::StatusCode::ok;  ///< too_few_points: < 3 points or collinear
};

/// Fits a plane to `cloud.positions[indices]` (non-finite points are skipped).
[[nodiscard]] WSM_PLANES_EXPORT PlaneFit fit_plane(const core::Cloud& cloud,
                                                   std::span<const std::uint32_t> indices);

struct PlaneExtractionParams {
  double inlier_threshold_m = 0.01;     ///< τ of seed 001 eq. (1)
  double normal_cos_threshold = 0.9;    ///< σ of eq. (2): |M·N| > σ for a sample's support
  std::size_t sample_points = 3000;     ///< stage 1 works on this many sampled points
  double min_sample_support = 0.05;     ///< a candidate needs this fraction of the sample
  std::size_t min_inliers = 3000;       ///< stage 2 accepts a plane with at least this many points
  int max_planes = 6;  ///< planes reported at most; at most 2 × max_planes candidates are tried
  int max_iterations = 1000;            ///< per plane; fewer when the adaptive bound is reached
  double confidence = 0.999;            ///< of having drawn one all-inlier triple
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: one per hardware thread. The same planes at any count.
  /// Apply eq. (2). Normals come from the `normals` argument, or, for an organized cloud
  /// without them, from the triangle fan of each sampled point only (cheap: stage 1 needs
  /// normals of its sample, not of the whole cloud). Unorganized clouds without normals are
  /// tested by position only.
  bool use_normals = true;
  OrganizedNormalParams normal_params{};
  /// Split each plane's inliers into connected components on the plane (split_plane_components
  /// with this cell), each its own bounded plane, refitted to its own points unless it holds
  /// nine tenths of them; when there are several, components with fewer than
  /// `min_component_inliers` points are dropped (their points are still removed).
  bool split_components = true;
  double component_cell_m = 0.03;
  std::size_t min_component_inliers = 1000;
  /// Fill each plane's bounds (OBB, hull, area; plane_bounds).
  bool compute_bounds = true;
  /// With bounds: planes whose hull is smaller than this are faces of objects, not the global
  /// planes this extraction is for (seed 001 §III); they are dropped with their points. 0.05 m²
  /// (22 × 22 cm) keeps a small shelf and drops a carton's side.
  double min_plane_area_m2 = 0.05;
};

struct ExtractedPlane {
  core::Plane plane;  ///< normal towards the sensor; bounds filled when compute_bounds
  std::vector<std::uint32_t> inliers;  ///< ascending
  double rmse_m = 0;
  int iterations = 0;  ///< RANSAC iterations spent on this plane
};

struct PlaneExtraction {
  std::vector<ExtractedPlane> planes;  ///< in the order found (largest first, typically)
  core::StatusCode status = core::StatusCode::ok;  ///< not_found (no plane), too_few_points
};

/// Two-stage RANSAC plane extraction (seed 001 §III): stage 1 draws triples from the keypoints
/// or a random sample of the points, and keeps the candidate (N, P1) whose sample support — points with
/// |N·(X − P1)| < τ (eq. 1) and, when `normals` is not empty, normal M with |M·N| > σ (eq. 2)
/// — is largest, with the number of draws chosen adaptively from that support and
/// `confidence`; stage 2 verifies the candidate with eq. (1) on all points, refits the plane to
/// its inliers by least squares twice, and removes them; the inliers are then split into
/// connected components on the plane, each refitted and bounded. Repeats until `max_planes` or no
/// candidate reaches `min_inliers`. `normals` is empty or one per point (NaN allowed).
/// Points are kept in a compact local-frame structure of arrays so the verification loop over
/// all points vectorizes.
/// `keypoints` (indices of cloud points, e.g. 3D SIFT keypoints) replace the random sample of
/// stage 1 when given, as seed 001 §III has it: triples are drawn from the keypoints not yet in
/// a plane (at most sample_points of them). Deterministic for a seed. Throws
/// std::invalid_argument for bad parameters, a normals array of the wrong length or a keypoint
/// index out of range.
[[nodiscard]] WSM_PLANES_EXPORT PlaneExtraction extract_planes(const core::Cloud& cloud,
                                                               std::span<const Eigen::Vector3f> normals,
                                                               const PlaneExtractionParams& params = {},
                                                               std::span<const std::uint32_t> keypoints = {});

}  // namespace wsm::planes
