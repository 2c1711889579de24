// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/pinhole_camera.h"
#include "wsm/io/export.h"

namespace wsm::io {

/// A camera calibration as files hold it: the pinhole part plus the lens distortion, which
/// the pinhole camera itself leaves out (images are undistorted before use).
struct CameraInfo {
  core::PinholeCamera camera;
  std::string distortion_model;     ///< e.g. "plumb_bob"; empty when the file has none
  std::vector<double> distortion;   ///< k1 k2 p1 p2 k3 ... as in the file
  std::optional<double> depth_scale;  ///< BOP depth_scale (raw × scale = millimetres), if given
};

struct IntrinsicsParams {
  /// Image size to use when the file gives none (7-Scenes camera-intrinsics.txt, PCL grabber
  /// XML); 0 = the file must give it.
  int fallback_width = 0;
  int fallback_height = 0;
};

/// Parses camera intrinsics, recognising the format from the content:
/// - JSON: {"fx","fy","cx","cy","width","height"} (wsm, BOP camera.json); Open3D's
///   {"width","height","intrinsic_matrix": 9 numbers column-major}; or {"K" | "cam_K": 9
///   numbers row-major, "width","height"}; optional "distortion": [...];
/// - YAML: ROS camera_info (image_width, image_height, camera_matrix.data,
///   distortion_model, distortion_coefficients.data) and OpenCV FileStorage calibration files
///   (!!opencv-matrix camera_matrix / distortion_coefficients);
/// - PCL grabber XML (<depth><focal_length_x>…</depth>);
/// - plain text: a 3×3 matrix (7-Scenes camera-intrinsics.txt) or "fx fy cx cy [width height]".
/// Throws FileError naming `source` when no format fits or a value is missing or invalid.
[[nodiscard]] WSM_IO_EXPORT CameraInfo parse_intrinsics(std::string_view content,
                                                        const std::string& source,
                                                        const IntrinsicsParams& params = {});

/// Reads an intrinsics file (see parse_intrinsics).
[[nodiscard]] WSM_IO_EXPORT CameraInfo read_intrinsics(const std::filesystem::path& path,
                                                       const IntrinsicsParams& params = {});

/// ROS camera_info YAML text for `info` (readable by ROS, OpenCV users and parse_intrinsics).
[[nodiscard]] WSM_IO_EXPORT std::string encode_camera_info_yaml(const CameraInfo& info,
                                                                std::string_view camera_name = "camera");

/// JSON text {"fx","fy","cx","cy","width","height", "distortion_model", "distortion"}.
[[nodiscard]] WSM_IO_EXPORT std::string encode_intrinsics_json(const CameraInfo& info);

/// Writes intrinsics atomically: JSON for a .json path, ROS camera_info YAML otherwise.
WSM_IO_EXPORT void write_intrinsics(const std::filesystem::path& path, const CameraInfo& info);

}  // namespace wsm::io
