// SPDX-License-Identifier: BSD-3-Clause
#include <future>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/features/keypoints.h"

namespace wsm::features {

KeypointSet rgbd_keypoints(const core::ImageU8& color, const core::Cloud& cloud, const SiftParams& sift,
                           const DepthLiftParams& lift) {
  if (static_cast<std::size_t>(color.width) != cloud.width || static_cast<std::size_t>(color.height) != cloud.height) {
    throw std::invalid_argument(core::format_message("wsm::features::rgbd_keypoints", "the image is ", color.width, "x",
                                                     color.height, " but the cloud ", cloud.width, "x", cloud.height,
                                                     ": they must be registered pixel for pixel"));
  }
  return lift_with_depth(detect_sift(color, sift), cloud, lift);
}

KeypointSet stereo_keypoints(const core::ImageU8& left, const core::ImageU8& right, const core::PinholeCamera& camera,
                             double baseline_m, const SiftParams& sift, const StereoMatchParams& match,
                             const core::Cloud* dense) {
  // The two detections are independent: the right one on another thread.
  auto right_kp = std::async(std::launch::async, [&] { return detect_sift(right, sift); });
  const KeypointSet left_kp = detect_sift(left, sift);
  return match_stereo(left_kp, right_kp.get(), camera, baseline_m, match, dense);
}

}  // namespace wsm::features
