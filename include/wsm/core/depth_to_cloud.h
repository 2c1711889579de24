// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <optional>

#include "wsm/core/cloud.h"
#include "wsm/core/export.h"
#include "wsm/core/image.h"
#include "wsm/core/pinhole_camera.h"

namespace wsm::core {

/// Metric depth (metres along +z) from raw sensor units: z = raw × `metres_per_unit`
/// (0.001 for millimetre PNGs, 1/5000 for TUM). A raw 0 becomes NaN (no measurement).
/// Throws std::invalid_argument when `metres_per_unit` is not finite and > 0.
[[nodiscard]] WSM_CORE_EXPORT ImageF32 depth_from_raw(const ImageU16& raw,
                                                      double metres_per_unit);

/// Organized cloud (width × height of the depth image) in the camera frame from metric depth:
/// each pixel back-projected through `camera`; NaN, ≤ 0, or outside [near_m, far_m] depths give
/// invalid (NaN) points.
/// Throws std::invalid_argument when the depth image is not one channel or its size differs
/// from the camera's.
[[nodiscard]] WSM_CORE_EXPORT Cloud cloud_from_depth(const ImageF32& depth,
                                                     const PinholeCamera& camera);

/// The depth image of an organized cloud (width × height of the cloud): each point's depth along
/// its sensor's +z (the cloud's points taken into the frame of T_cloud_sensor), NaN where the
/// point is not finite; the inverse of cloud_from_depth. Throws std::invalid_argument for an
/// unorganized cloud.
[[nodiscard]] WSM_CORE_EXPORT ImageF32 depth_from_cloud(const Cloud& cloud);

/// As `cloud_from_depth`, with per-point colours from an RGB image registered to the depth
/// image (same size). Throws std::invalid_argument when `color` is not 3-channel or its size
/// differs from the depth image's.
[[nodiscard]] WSM_CORE_EXPORT Cloud cloud_from_rgbd(const ImageF32& depth, const ImageU8& color,
                                                    const PinholeCamera& camera);

/// The RGB image an organized coloured cloud carries (an organized PCD's rgb field), width ×
/// height of the cloud. Throws std::invalid_argument for an unorganized or colourless cloud.
[[nodiscard]] WSM_CORE_EXPORT ImageU8 color_image(const Cloud& cloud);

/// The pinhole camera of an organized cloud in its camera frame, recovered from its points: a
/// least-squares fit of u = fx·x/z + cx and v = fy·y/z + cy over the finite points (for
/// organized PCD files that carry no intrinsics, so that free space can be traced through
/// their pixels). nullopt when the cloud is not organized, has fewer than 100 finite points, or
/// the fit leaves a pixel residual above `max_rms_px` (the points are not a pinhole image,
/// e.g. already transformed out of the camera frame).
[[nodiscard]] WSM_CORE_EXPORT std::optional<PinholeCamera> fit_pinhole(const Cloud& cloud, double max_rms_px = 0.5);

}  // namespace wsm::core
