// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sensing/depth_registration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "calibration_cv.h"

namespace wsm::sensing {

DepthToColorRegistrar::DepthToColorRegistrar(const io::CameraInfo& depth_camera, const io::CameraInfo& color_camera,
                                             const core::Pose& T_color_depth)
    : depth_camera_(depth_camera), color_camera_(color_camera), T_color_depth_(T_color_depth) {
  depth_camera.camera.validate("wsm::register_depth_to_color depth camera");
  color_camera.camera.validate("wsm::register_depth_to_color colour camera");
  if (!T_color_depth.matrix().allFinite() || !core::is_rigid(T_color_depth, 1e-6)) {
    throw std::invalid_argument("[wsm::register_depth_to_color] T_color_depth must be a finite rigid transform");
  }
  const int w = depth_camera.camera.width, h = depth_camera.camera.height;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
  }
  std::vector<cv::Point2f> normalised;
  cv::undistortPoints(pixels, normalised, camera_matrix(depth_camera.camera), distortion_of(depth_camera), cv::noArray(),
                      cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-9));
  rays_.reserve(normalised.size());
  for (const auto& n : normalised) rays_.emplace_back(n.x, n.y);
}

DepthRegistrationResult DepthToColorRegistrar::register_depth(const core::ImageF32& depth) const {
  const auto& dc = depth_camera_.camera;
  if (depth.width != dc.width || depth.height != dc.height || depth.channels != 1) {
    throw std::invalid_argument("[wsm::register_depth_to_color] the depth image is " + std::to_string(depth.width) + "x" +
                                std::to_string(depth.height) + "x" + std::to_string(depth.channels) +
                                ", the depth camera " + std::to_string(dc.width) + "x" + std::to_string(dc.height) + "x1");
  }
  DepthRegistrationResult result;
  const auto& cc = color_camera_.camera;
  result.depth = core::ImageF32(cc.width, cc.height, 1, std::nanf(""));
  std::vector<cv::Point3d> points;
  std::vector<float> z;
  for (std::size_t k = 0; k < depth.data.size(); ++k) {
    const float d = depth.data[k];
    if (!(std::isfinite(d) && d > 0)) continue;
    const Eigen::Vector3d p = T_color_depth_ * Eigen::Vector3d(rays_[k].x() * d, rays_[k].y() * d, d);
    points.emplace_back(p.x(), p.y(), p.z());
    z.push_back(d);
  }
  result.source_valid = z.size();
  if (z.empty()) return result;
  std::vector<cv::Point2d> projected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(cc), distortion_of(color_camera_),
                    projected);
  // A depth pixel at depth z_d seen from the colour camera at z_c spans about
  // (fx_colour / fx_depth) · (z_d / z_c) colour pixels; a quarter more closes the pinholes that
  // rounding and the lenses' distortion leave between neighbouring splats.
  const double ratio = cc.fx / dc.fx;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double zc = points[k].z;
    if (!(zc > 0) || !std::isfinite(projected[k].x) || !std::isfinite(projected[k].y)) continue;
    const double span = std::max(1.0, 1.25 * ratio * z[k] / zc);
    // The colour pixels whose centres lie in the point's footprint (at least the nearest one).
    const double x = projected[k].x, y = projected[k].y;
    int u_lo = static_cast<int>(std::ceil(x - span / 2)), u_hi = static_cast<int>(std::floor(x + span / 2));
    int v_lo = static_cast<int>(std::ceil(y - span / 2)), v_hi = static_cast<int>(std::floor(y + span / 2));
    if (u_lo > u_hi) u_lo = u_hi = static_cast<int>(std::lround(x));
    if (v_lo > v_hi) v_lo = v_hi = static_cast<int>(std::lround(y));
    if (u_hi < 0 || v_hi < 0 || u_lo >= cc.width || v_lo >= cc.height) continue;
    ++result.projected;
    const float zf = static_cast<float>(zc);
    for (int v = std::max(0, v_lo); v <= std::min(cc.height - 1, v_hi); ++v) {
      for (int u = std::max(0, u_lo); u <= std::min(cc.width - 1, u_hi); ++u) {
        float& out = result.depth.at(u, v);
        if (!(out <= zf)) out = zf;  // NaN or farther: the nearer point wins
      }
    }
  }
  return result;
}

DepthRegistrationResult register_depth_to_color(const core::ImageF32& depth, const io::CameraInfo& depth_camera,
                                                const io::CameraInfo& color_camera, const core::Pose& T_color_depth) {
  return DepthToColorRegistrar(depth_camera, color_camera, T_color_depth).register_depth(depth);
}

}  // namespace wsm::sensing
