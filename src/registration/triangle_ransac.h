// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Step (iii) of seed 001 §VI made robust: RANSAC over 3-match samples, each screened by the 3D
// triangle constraint of seed 000 §3.2 (a rigid motion keeps the triangle's side lengths) before
// Horn's closed-form pose is computed from it. Private to registration.

#include <vector>

#include "wsm/core/pose.h"
#include "wsm/features/triangle_verification.h"
#include "wsm/registration/register_views.h"

namespace wsm::registration {

struct RansacResult {
  bool found = false;
  core::Pose T_target_source = core::Pose::Identity();
  std::vector<std::uint32_t> inliers;  ///< indices into the pairs
  double rmse_m = 0;
  int iterations = 0;
};

/// `pairs[i].model` is the source point, `.scene` the target point, `.range` the source
/// point's distance from its sensor (the noise grows with it). Returns the distinct hypotheses
/// (poses more than 3 cm or 3° apart) with at least min_inliers inliers, each refitted to its
/// inliers, most inliers first, at most `max_candidates`:
/// repeated texture (a tiled floor, a printed cloth, a row of equal boxes) gives a wrong
/// transform nearly as many matches as the right one, and only the points can tell them apart.
/// Deterministic for params.seed.
[[nodiscard]] std::vector<RansacResult> triangle_ransac(const std::vector<features::MatchPoint>& pairs,
                                                        const FeatureRegistrationParams& params,
                                                        std::size_t max_candidates = 6);

/// The verification parameters of `params` (tolerances, inlier distance) in the form
/// features::inliers_of takes.
[[nodiscard]] features::VerifyParams verify_params(const FeatureRegistrationParams& params);

}  // namespace wsm::registration
