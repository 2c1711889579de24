// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Step (ii) of seed 001 §VI: the reduced target keypoints matched with the source's, by a
// kd-forest over the source descriptors and Lowe's ratio test. Private to registration.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/features/keypoints.h"
#include "wsm/registration/register_views.h"

namespace wsm::registration {

struct KeypointMatch {
  std::uint32_t target = 0;
  std::uint32_t source = 0;
  std::uint32_t distance2 = 0;  ///< squared descriptor distance
};

/// Matches of `target_subset` (indices into target) among all source keypoints, nearest in
/// descriptor space first; see FeatureRegistrationParams for the tests applied.
[[nodiscard]] std::vector<KeypointMatch> match_keypoints(const features::KeypointSet& target,
                                                         std::span<const std::uint32_t> target_subset,
                                                         const features::KeypointSet& source,
                                                         const FeatureRegistrationParams& params,
                                                         const std::optional<core::Pose>& guess);

}  // namespace wsm::registration
