// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A view as `wsm register` and `wsm model` need it: points, 3D keypoints (when it has an image)
// and planes, plus the camera pose and ground truth the input carries.

#include <optional>
#include <string>
#include <vector>

#include "load_input.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/io/dataset.h"
#include "wsm/registration/register_views.h"

namespace wsm::cli {

struct ViewInput {
  std::string name;
  registration::PreparedView prepared;
  bool has_image = false;  ///< keypoints could be detected (features registration possible)
  core::ImageU8 image;     ///< the colour (or left) image, when there is one
  std::optional<core::PinholeCamera> camera;
  std::optional<core::Pose> T_world_camera;  ///< from the input (kinematics or ground truth)
  std::vector<io::GroundTruthObject> truth;
  double keypoints_ms = 0;
};

/// A dataset frame: its organized cloud (stereo views: dense stereo over [min, max] depth), SIFT
/// keypoints lifted in 3D, planes.
[[nodiscard]] ViewInput frame_view(io::Frame frame, double min_depth_m, double max_depth_m);

/// Whatever `wsm info` reads, frame `frame` of a dataset (chosen by the command's `frame_option`). Clouds without an image registered
/// with them (unorganized or colourless) give points and planes only.
[[nodiscard]] ViewInput load_view_input(const std::string& path, const RgbdOptions& rgbd, std::size_t frame,
                                        const std::string& frame_option, double min_depth_m, double max_depth_m);

}  // namespace wsm::cli
