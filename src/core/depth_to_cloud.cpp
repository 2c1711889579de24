// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/depth_to_cloud.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

ImageF32 depth_from_raw(const ImageU16& raw, double metres_per_unit) {
  if (!(std::isfinite(metres_per_unit) && metres_per_unit > 0)) {
    throw std::invalid_argument(format_message("wsm::core::depth_from_raw", "metres_per_unit=",
                                               metres_per_unit, " must be finite and > 0"));
  }
  if (raw.channels != 1) {
    throw std::invalid_argument(format_message("wsm::core::depth_from_raw", "raw has ",
                                               raw.channels, " channels, expected 1"));
  }
  ImageF32 depth(raw.width, raw.height, 1);
  const auto scale = static_cast<float>(metres_per_unit);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < raw.data.size(); ++i) {
    depth.data[i] = raw.data[i] == 0 ? nan : static_cast<float>(raw.data[i]) * scale;
  }
  return depth;
}

namespace {

void check_depth(const char* where, const ImageF32& depth, const PinholeCamera& camera) {
  camera.validate(where);
  if (depth.channels != 1) {
    throw std::invalid_argument(
        format_message(where, "depth has ", depth.channels, " channels, expected 1"));
  }
  if (depth.width != camera.width || depth.height != camera.height) {
    throw std::invalid_argument(format_message(where, "depth is ", depth.width, "x", depth.height,
                                               " but the camera is ", camera.width, "x",
                                               camera.height));
  }
}

// Back-projection with the per-column and per-row factors precomputed, so the inner loop is
// two multiplies per point: x = (u - cx)/fx · z, y = (v - cy)/fy · z.
Cloud back_project(const ImageF32& depth, const PinholeCamera& camera) {
  const auto w = static_cast<std::size_t>(depth.width);
  const auto h = static_cast<std::size_t>(depth.height);
  Cloud cloud;
  cloud.width = w;
  cloud.height = h;
  cloud.positions.resize(w * h);
  std::vector<float> kx(w);
  for (std::size_t u = 0; u < w; ++u) kx[u] = static_cast<float>((double(u) - camera.cx) / camera.fx);
  const auto z_min = static_cast<float>(camera.near_m);
  const auto z_max = static_cast<float>(camera.far_m);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t v = 0; v < h; ++v) {
    const auto ky = static_cast<float>((double(v) - camera.cy) / camera.fy);
    const float* row = depth.data.data() + v * w;
    Eigen::Vector3f* out = cloud.positions.data() + v * w;
    for (std::size_t u = 0; u < w; ++u) {
      const float z = row[u];
      // The comparison is false for NaN, so NaN depth also lands in the invalid branch.
      out[u] = (z >= z_min && z <= z_max) ? Eigen::Vector3f(kx[u] * z, ky * z, z)
                                          : Eigen::Vector3f(nan, nan, nan);
    }
  }
  return cloud;
}

}  // namespace

Cloud cloud_from_depth(const ImageF32& depth, const PinholeCamera& camera) {
  check_depth("wsm::core::cloud_from_depth", depth, camera);
  return back_project(depth, camera);
}

Cloud cloud_from_rgbd(const ImageF32& depth, const ImageU8& color, const PinholeCamera& camera) {
  constexpr const char* where = "wsm::core::cloud_from_rgbd";
  check_depth(where, depth, camera);
  if (color.channels != 3 || color.width != depth.width || color.height != depth.height) {
    throw std::invalid_argument(format_message(where, "color is ", color.width, "x", color.height,
                                               "x", color.channels, " but depth is ", depth.width,
                                               "x", depth.height, " (expected RGB, same size)"));
  }
  Cloud cloud = back_project(depth, camera);
  cloud.colors.resize(cloud.positions.size());
  const std::uint8_t* px = color.data.data();
  for (std::size_t i = 0; i < cloud.colors.size(); ++i, px += 3) {
    cloud.colors[i] = Rgb8{px[0], px[1], px[2]};
  }
  return cloud;
}

ImageU8 color_image(const Cloud& cloud) {
  cloud.check_consistent("wsm::core::color_image");
  if (!cloud.is_organized() || !cloud.has_colors()) {
    throw std::invalid_argument(format_message("wsm::core::color_image", "needs an organized cloud with colours (got ",
                                               cloud.width, "x", cloud.height, cloud.has_colors() ? "" : ", no colours",
                                               ")"));
  }
  ImageU8 img(static_cast<int>(cloud.width), static_cast<int>(cloud.height), 3);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    img.data[3 * i] = cloud.colors[i].r;
    img.data[3 * i + 1] = cloud.colors[i].g;
    img.data[3 * i + 2] = cloud.colors[i].b;
  }
  return img;
}

std::optional<PinholeCamera> fit_pinhole(const Cloud& cloud, double max_rms_px) {
  cloud.check_consistent("wsm::core::fit_pinhole");
  if (!cloud.is_organized()) return std::nullopt;
  // Normal equations of [x/z 1]·[fx cx]ᵀ = u and [y/z 1]·[fy cy]ᵀ = v.
  Eigen::Matrix2d Au = Eigen::Matrix2d::Zero(), Av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  std::size_t n = 0;
  for (std::size_t v = 0; v < cloud.height; ++v) {
    for (std::size_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.positions[cloud.index(u, v)];
      if (!p.allFinite() || p.z() <= 0) continue;
      const Eigen::Vector2d a(p.x() / p.z(), 1.0), b(p.y() / p.z(), 1.0);
      Au += a * a.transpose();
      bu += a * static_cast<double>(u);
      Av += b * b.transpose();
      bv += b * static_cast<double>(v);
      ++n;
    }
  }
  if (n < 100) return std::nullopt;
  const Eigen::Vector2d su = Au.ldlt().solve(bu), sv = Av.ldlt().solve(bv);
  if (!su.allFinite() || !sv.allFinite() || su[0] <= 0 || sv[0] <= 0) return std::nullopt;
  double sq = 0;
  for (std::size_t v = 0; v < cloud.height; ++v) {
    for (std::size_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.positions[cloud.index(u, v)];
      if (!p.allFinite() || p.z() <= 0) continue;
      const double du = su[0] * p.x() / p.z() + su[1] - static_cast<double>(u);
      const double dv = sv[0] * p.y() / p.z() + sv[1] - static_cast<double>(v);
      sq += du * du + dv * dv;
    }
  }
  if (std::sqrt(sq / static_cast<double>(n)) > max_rms_px) return std::nullopt;
  PinholeCamera cam;
  cam.fx = su[0];
  cam.cx = su[1];
  cam.fy = sv[0];
  cam.cy = sv[1];
  cam.width = static_cast<int>(cloud.width);
  cam.height = static_cast<int>(cloud.height);
  return cam;
}

ImageF32 depth_from_cloud(const Cloud& cloud) {
  if (!cloud.is_organized()) {
    throw std::invalid_argument(format_message("wsm::core::depth_from_cloud", "the cloud of ", cloud.size(),
                                               " points is not organized"));
  }
  ImageF32 depth(static_cast<int>(cloud.width), static_cast<int>(cloud.height), 1,
                 std::numeric_limits<float>::quiet_NaN());
  const bool sensor_frame = cloud.T_cloud_sensor.matrix() == Eigen::Matrix4d::Identity();
  const Eigen::Isometry3d T_sensor_cloud = cloud.T_cloud_sensor.inverse();
  for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
    const Eigen::Vector3f& p = cloud.positions[i];
    if (!p.allFinite()) continue;
    depth.data[i] = sensor_frame ? p.z() : static_cast<float>((T_sensor_cloud * p.cast<double>()).z());
  }
  return depth;
}

}  // namespace wsm::core
