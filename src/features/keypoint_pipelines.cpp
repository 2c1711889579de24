// SPDX-License-Identifier: BSD-3-Clause
#include <future>

#include "wsm/features/keypoints.h"

namespace wsm::features {

KeypointSet rgbd_keypoints(const core::ImageU8& color, const core::Cloud& cloud, const SiftParams& sift,
                           const DepthLiftParams& lift) {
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
