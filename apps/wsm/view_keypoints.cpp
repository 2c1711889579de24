// SPDX-License-Identifier: BSD-3-Clause
#include "view_keypoints.h"

#include <stdexcept>

#include "wsm/sensing/stereo.h"

namespace wsm::cli {

core::Cloud stereo_view_cloud(const core::ImageU8& left, const core::ImageU8& right, const core::PinholeCamera& camera,
                              double baseline_m, double min_depth_m, double max_depth_m) {
  return sensing::stereo_to_cloud(left, right, camera, baseline_m,
                                  sensing::StereoParams::for_depth_range(camera.fx, baseline_m, min_depth_m, max_depth_m));
}

features::KeypointSet view_keypoints(const core::ImageU8& image, const core::ImageU8& right, const core::Cloud& cloud,
                                     const std::optional<core::PinholeCamera>& camera, double baseline_m,
                                     double min_depth_m, double max_depth_m) {
  if (right.empty()) return features::rgbd_keypoints(image, cloud, {}, {.focal_px = camera ? camera->fx : 0.0});
  if (!camera) throw std::invalid_argument("a stereo view needs its intrinsics");
  return features::stereo_keypoints(image, right, *camera, baseline_m, {},
                                    {.min_depth_m = min_depth_m, .max_depth_m = max_depth_m}, &cloud);
}

}  // namespace wsm::cli
