// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What a registration of one view (the source) onto another (the target) found.

#include <Eigen/Core>
#include <cstddef>

#include "wsm/core/pose.h"
#include "wsm/core/status.h"

namespace wsm::registration {

/// Where a registration spent its time, ms.
struct RegistrationTiming {
  double match_ms = 0;   ///< descriptor matching (features)
  double ransac_ms = 0;  ///< triangle-screened RANSAC (features)
  double refine_ms = 0;  ///< joint keypoint + plane refinement (features)
  double icp_ms = 0;     ///< ICP (alone, or refining the feature result)
  double total_ms = 0;
};

/// T_target_source maps source coordinates into the target's (`wsm register A B` prints it as
/// T_a_b: A is the target).
struct RegistrationResult {
  /// ok; not_found (no consistent transform: no overlap, too few matches); too_few_points
  /// (an input without enough keypoints or points); not_converged (ICP at its iteration limit:
  /// the pose is still the best found).
  core::StatusCode status = core::StatusCode::not_found;
  core::Pose T_target_source = core::Pose::Identity();
  // Of the last stage: the features for `features`, ICP for `icp` and `features+icp`.
  std::size_t inliers = 0;  ///< keypoint matches (features) or point pairs (ICP) at the result
  double rmse_m = 0;        ///< of those inliers
  bool converged = false;   ///< features: a consistent transform; ICP: stopped on its tolerances
  int iterations = 0;       ///< RANSAC draws (features) or ICP iterations
  /// Covariance of a small correction δ = (rotation vector, rad; translation, m) applied on the
  /// left of T_target_source (T ← exp(δ)·T), in the target frame. Infinite diagonal entries mark
  /// directions the data do not constrain.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // Features only.
  std::size_t matches = 0;          ///< descriptor matches after the ratio test
  std::size_t keypoint_inliers = 0; ///< of them, consistent with the feature pose
  int ransac_draws = 0;
  std::size_t planar_keypoints = 0; ///< target keypoints on its planes (the reduced set S'_{t−1})
  bool used_planes = false;         ///< false: fell back to all keypoints
  std::size_t plane_pairs = 0;      ///< plane correspondences used in the refinement
  std::size_t hypotheses = 0;       ///< distinct RANSAC hypotheses the points chose among
  double overlap = -1;              ///< share of source points on the target at the chosen one (−1: not measured)
  /// Share of the source points off their planes that the target's depth view saw through at
  /// the result (−1: no depth view of the target). Near 0 for a true transform.
  double free_space_violations = -1;
  RegistrationTiming timing;
};

}  // namespace wsm::registration
