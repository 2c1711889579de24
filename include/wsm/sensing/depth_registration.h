// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Depth registered to the colour camera: what depth-to-colour extrinsics are for (seed 003
// §IV: the TOF points must be brought into the RGB camera's frame before colour and depth can
// be used together).

#include <Eigen/Core>
#include <vector>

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

/// Registers a stream of depth images from one rig: the depth camera's undistorted ray of
/// every pixel is computed once at construction (the per-pixel lens inversion is most of a
/// registration's time), so each frame only lifts, moves, projects and splats. Throws
/// std::invalid_argument for invalid cameras or a non-rigid transform. Thread-safe after
/// construction.
class WSM_SENSING_EXPORT DepthToColorRegistrar {
 public:
  DepthToColorRegistrar(const io::CameraInfo& depth_camera, const io::CameraInfo& color_camera,
                        const core::Pose& T_color_depth);
  /// See register_depth_to_color.
  [[nodiscard]] DepthRegistrationResult register_depth(const core::ImageF32& depth) const;

 private:
  io::CameraInfo depth_camera_, color_camera_;
  core::Pose T_color_depth_;
  std::vector<Eigen::Vector2f> rays_;  ///< normalised (x/z, y/z) of each depth pixel, row-major
};

/// Re-projects a depth image into the colour camera (a DepthToColorRegistrar used once): every valid depth pixel is lifted to 3D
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
