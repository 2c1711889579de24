// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What `wsm recognize` and `wsm octree --db` both do with a view: the dense cloud of a stereo
// pair, and the view's 3D SIFT keypoints (stereo-sis for a pair, lifted with depth otherwise).

#include <optional>

#include "wsm/core/cloud.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/features/keypoints.h"

namespace wsm::cli {

/// The organized cloud of a rectified pair, matched over disparities of [min_depth_m, max_depth_m].
[[nodiscard]] core::Cloud stereo_view_cloud(const core::ImageU8& left, const core::ImageU8& right,
                                            const core::PinholeCamera& camera, double baseline_m, double min_depth_m,
                                            double max_depth_m);

/// Stereo-sis keypoints when `right` is not empty (the dense `cloud` checks them), else SIFT
/// keypoints of `image` lifted with the registered organized `cloud`.
[[nodiscard]] features::KeypointSet view_keypoints(const core::ImageU8& image, const core::ImageU8& right,
                                                   const core::Cloud& cloud,
                                                   const std::optional<core::PinholeCamera>& camera,
                                                   double baseline_m, double min_depth_m, double max_depth_m);

}  // namespace wsm::cli
