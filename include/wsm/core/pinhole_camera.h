// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <optional>

#include "wsm/core/export.h"

namespace wsm::core {

/// A pinhole camera without distortion, OpenCV convention: +z forward, +x right, +y down;
/// pixel (u, v) = (fx·x/z + cx, fy·y/z + cy), with (0, 0) the centre of the top-left pixel.
/// `near_m` / `far_m` clip rendering and bound valid depths.
struct WSM_CORE_EXPORT PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  double near_m = 0.05;
  double far_m = 20.0;

  /// Throws std::invalid_argument naming `where` unless the focal lengths are finite and > 0,
  /// the principal point finite, the size > 0 and 0 < near_m < far_m.
  void validate(const char* where) const;

  /// Pixel of a point in the camera frame; nullopt when the point is not in front (z <= 0) or
  /// not finite. The pixel may lie outside the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;

  /// Point in the camera frame at depth `z_m` (along +z) through pixel (u, v).
  [[nodiscard]] Eigen::Vector3d back_project(double u, double v, double z_m) const {
    return {(u - cx) * z_m / fx, (v - cy) * z_m / fy, z_m};
  }

  /// True when (u, v) lies inside the image, i.e. in [-0.5, width-0.5) × [-0.5, height-0.5).
  [[nodiscard]] bool contains(const Eigen::Vector2d& uv) const {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 && uv.y() < height - 0.5;
  }

  /// The 3×3 intrinsic matrix K.
  [[nodiscard]] Eigen::Matrix3d intrinsic_matrix() const;

  /// The same camera for an image scaled by `factor` (e.g. 0.5 for half resolution).
  [[nodiscard]] PinholeCamera scaled(double factor) const;
};

}  // namespace wsm::core
