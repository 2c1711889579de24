// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The refinement after RANSAC: Gauss-Newton on the keypoint pairs and on point-to-plane terms
// of the source's plane points against the target's planes (the global planes of seed 001 §III
// are the most accurate structure of a view: thousands of points fitted to three parameters).
// Private to registration.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/pose.h"
#include "wsm/features/triangle_verification.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/registration/register_views.h"

namespace wsm::registration {

struct Refinement {
  core::Pose T_target_source = core::Pose::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::size_t plane_pairs = 0;
};

/// Refines `T` from the inlier keypoint pairs (`pairs[inliers]`) and, when params.refine_with_planes,
/// the source planes (points of `source_cloud`) paired with target planes at T. The covariance
/// is σ²(JᵀWJ)⁻¹ of the final linearization, with σ² the weighted residual variance.
[[nodiscard]] Refinement refine_with_planes(const core::Pose& T, const std::vector<features::MatchPoint>& pairs,
                                            const std::vector<std::uint32_t>& inliers,
                                            std::span<const planes::ExtractedPlane> target_planes,
                                            std::span<const planes::ExtractedPlane> source_planes,
                                            const core::Cloud* source_cloud, const FeatureRegistrationParams& params);

}  // namespace wsm::registration
