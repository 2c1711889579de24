// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/pinhole_camera.h"

#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

void PinholeCamera::validate(const char* where) const {
  auto fail = [&](const char* name, double value, const char* rule) {
    throw std::invalid_argument(format_message(where, name, "=", value, " ", rule));
  };
  if (!(std::isfinite(fx) && fx > 0)) fail("fx", fx, "must be finite and > 0");
  if (!(std::isfinite(fy) && fy > 0)) fail("fy", fy, "must be finite and > 0");
  if (!std::isfinite(cx)) fail("cx", cx, "must be finite");
  if (!std::isfinite(cy)) fail("cy", cy, "must be finite");
  if (width <= 0) fail("width", width, "must be > 0");
  if (height <= 0) fail("height", height, "must be > 0");
  if (!(std::isfinite(near_m) && near_m > 0)) fail("near_m", near_m, "must be finite and > 0");
  if (!(std::isfinite(far_m) && far_m > near_m)) fail("far_m", far_m, "must be > near_m");
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p) const {
  if (!p.allFinite() || p.z() <= 0) return std::nullopt;
  return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
}

Eigen::Matrix3d PinholeCamera::intrinsic_matrix() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

PinholeCamera PinholeCamera::scaled(double factor) const {
  if (!(std::isfinite(factor) && factor > 0)) {
    throw std::invalid_argument(
        format_message("wsm::core::PinholeCamera::scaled", "factor=", factor, " must be > 0"));
  }
  PinholeCamera c = *this;
  c.fx *= factor;
  c.fy *= factor;
  // Pixel centres: a pixel centre u maps to (u + 0.5) * factor - 0.5.
  c.cx = (cx + 0.5) * factor - 0.5;
  c.cy = (cy + 0.5) * factor - 0.5;
  c.width = static_cast<int>(std::lround(width * factor));
  c.height = static_cast<int>(std::lround(height * factor));
  return c;
}

}  // namespace wsm::core
