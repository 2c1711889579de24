// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Depth registered to the colour camera: what depth-to-colour extrinsics are for (seed 003
// §IV: the TOF points must be brought into the RGB camera's frame before colour and depth can
// be used together).

#include "wsm/core/image.h"
#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

struct DepthRegistrationResult {
  core::ImageF32 depth;        ///< colour camera's size; depth along its +z, metres; NaN = none
  std::size_t source_valid = 0;  ///< valid input depth pixels
  std::size_t projected = 0;     ///< of those, how many landed in the colour image
};

/// Re-projects a depth image into the colour camera: every valid depth pixel is lifted to 3D
/// (undistorted with the depth camera's lens model), moved by T_color_depth and projected into
/// the colour camera (with its distortion); nearer points win (a z-buffer), so surfaces the
/// colour camera cannot see are hidden. Each point covers a square as large as a depth pixel
/// appears in the colour image, so a lower-resolution depth camera leaves no pinholes.
/// Throws std::invalid_argument when the depth image's size is not the depth camera's, or for
/// invalid cameras or a non-rigid transform.
[[nodiscard]] WSM_SENSING_EXPORT DepthRegistrationResult register_depth_to_color(const core::ImageF32& depth,
                                                                                 const io::CameraInfo& depth_camera,
                                                                                 const io::CameraInfo& color_camera,
                                                                                 const core::Pose& T_color_depth);

}  // namespace wsm::sensing
