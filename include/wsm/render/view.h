// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <variant>

#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/render/export.h"

namespace wsm::render {

/// A parallel-projection camera looking along its +z axis (+x right, +y down, as the pinhole
/// camera): the image covers [-width_m/2, width_m/2] × [-height_m/2, height_m/2] in camera x, y
/// with `width` × `height` pixels, and depths in [near_m, far_m]. The accessibility analysis
/// views a target this way from outside its locality sphere (seed 000 §4.1).
struct OrthographicCamera {
  int width = 0, height = 0;
  double width_m = 0, height_m = 0;
  double near_m = 0.01, far_m = 10.0;

  /// Throws std::invalid_argument naming `where` unless sizes and extents are > 0 and
  /// 0 <= near_m < far_m.
  void validate(const char* where) const;
};

/// Where a camera is and how it projects.
struct View {
  std::variant<core::PinholeCamera, OrthographicCamera> camera;
  core::Pose T_world_camera = core::Pose::Identity();

  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  [[nodiscard]] double near_m() const;
  [[nodiscard]] double far_m() const;
};

/// The OpenGL clip matrix of a camera, from camera coordinates (OpenCV axes) to clip space.
/// NDC x = (u + 0.5)·2/W − 1 and NDC y = (v + 0.5)·2/H − 1, so framebuffer row r is image row
/// r (no flip on read-back); NDC z maps near_m → −1 and far_m → +1; clip w = z for pinhole
/// cameras and 1 for orthographic ones.
[[nodiscard]] WSM_RENDER_EXPORT Eigen::Matrix4d clip_from_camera(const View& view);

}  // namespace wsm::render
