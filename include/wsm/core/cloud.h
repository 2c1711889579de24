// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wsm/core/export.h"

namespace wsm::core {

/// An 8-bit RGB colour.
struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

/// Axis-aligned bounds of the finite points of a cloud, in the cloud's frame (metres).
/// `valid` is false when the cloud has no finite point.
struct Bounds3 {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool valid = false;
};

/// Bounds of the finite entries of `points` (NaN/Inf entries are skipped).
[[nodiscard]] WSM_CORE_EXPORT Bounds3 compute_bounds(const std::vector<Eigen::Vector3f>& points);

/// A point cloud stored as a structure of arrays.
///
/// - `positions` holds one entry per point, in metres, in the cloud's frame. A NaN coordinate
///   marks an invalid point (no measurement); organized clouds keep such points so that pixel
///   (u, v) stays at index v * width + u.
/// - `colors`, `normals` and `intensities` are either empty (the attribute is absent) or exactly
///   as long as `positions`.
/// - `width` × `height` is the pixel grid for an organized cloud (`height` > 1); an unorganized
///   cloud has `height` == 1 and `width` == number of points.
/// - `T_cloud_sensor` is the sensor's pose in the cloud's frame (the PCD VIEWPOINT).
///
/// A plain value type: not thread-safe for concurrent writes; concurrent reads are fine.
struct WSM_CORE_EXPORT Cloud {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Rgb8> colors;
  std::vector<Eigen::Vector3f> normals;
  std::vector<float> intensities;
  std::size_t width = 0;
  std::size_t height = 1;
  Eigen::Isometry3d T_cloud_sensor = Eigen::Isometry3d::Identity();

  /// An unorganized cloud of `n` points (positions zero-initialised).
  static Cloud unorganized(std::size_t n);
  /// An organized cloud of `width` × `height` points, all invalid (NaN).
  static Cloud organized(std::size_t width, std::size_t height);

  [[nodiscard]] std::size_t size() const { return positions.size(); }
  [[nodiscard]] bool empty() const { return positions.empty(); }
  [[nodiscard]] bool is_organized() const { return height > 1; }
  [[nodiscard]] bool has_colors() const { return !colors.empty(); }
  [[nodiscard]] bool has_normals() const { return !normals.empty(); }
  [[nodiscard]] bool has_intensities() const { return !intensities.empty(); }

  /// Index of pixel (u, v) in an organized cloud.
  [[nodiscard]] std::size_t index(std::size_t u, std::size_t v) const { return v * width + u; }

  /// True when all three coordinates of point `i` are finite.
  [[nodiscard]] bool is_finite(std::size_t i) const { return positions[i].allFinite(); }

  /// Number of points whose position is finite.
  [[nodiscard]] std::size_t count_finite() const;

  /// Bounds of the finite points.
  [[nodiscard]] Bounds3 bounds() const { return compute_bounds(positions); }

  /// Names of the stored fields in PCD order: x y z, then rgb, normal_x normal_y normal_z,
  /// intensity as present.
  [[nodiscard]] std::vector<std::string> field_names() const;

  /// Throws std::invalid_argument naming `where` when the arrays' lengths disagree with each
  /// other or with width × height.
  void check_consistent(const char* where) const;
};

/// `cloud` expressed in another frame: positions (and normals, rotated) mapped by T_new_cloud,
/// invalid points kept invalid, and T_cloud_sensor becomes T_new_cloud · T_cloud_sensor. Used
/// to bring a registered view into the model's frame.
[[nodiscard]] WSM_CORE_EXPORT Cloud transformed(const Cloud& cloud, const Eigen::Isometry3d& T_new_cloud);

}  // namespace wsm::core
