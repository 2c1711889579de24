// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/cloud.h"

#include <limits>
#include <stdexcept>

#include "core/check_length.h"
#include "wsm/core/format.h"

namespace wsm::core {

Cloud Cloud::unorganized(std::size_t n) {
  Cloud cloud;
  cloud.positions.assign(n, Eigen::Vector3f::Zero());
  cloud.width = n;
  cloud.height = 1;
  return cloud;
}

Cloud Cloud::organized(std::size_t width, std::size_t height) {
  Cloud cloud;
  cloud.positions.assign(width * height,
                         Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  cloud.width = width;
  cloud.height = height;
  return cloud;
}

std::size_t Cloud::count_finite() const {
  std::size_t n = 0;
  for (const auto& p : positions) n += p.allFinite() ? 1 : 0;
  return n;
}

Bounds3 compute_bounds(const std::vector<Eigen::Vector3f>& points) {
  Bounds3 b;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    b.valid = true;
  }
  if (b.valid) {
    b.min = lo.cast<double>();
    b.max = hi.cast<double>();
  }
  return b;
}

std::vector<std::string> Cloud::field_names() const {
  std::vector<std::string> names{"x", "y", "z"};
  if (has_colors()) names.emplace_back("rgb");
  if (has_normals()) names.insert(names.end(), {"normal_x", "normal_y", "normal_z"});
  if (has_intensities()) names.emplace_back("intensity");
  return names;
}

void Cloud::check_consistent(const char* where) const {
  const std::size_t n = positions.size();
  check_attribute_length(where, "colors", colors.size(), n, "cloud's point");
  check_attribute_length(where, "normals", normals.size(), n, "cloud's point");
  check_attribute_length(where, "intensities", intensities.size(), n, "cloud's point");
  if (height == 0 || width * height != n) {
    throw std::invalid_argument(format_message(where, "width*height=", width, "*", height,
                                               " does not match the ", n, " points"));
  }
}

Cloud transformed(const Cloud& cloud, const Eigen::Isometry3d& T_new_cloud) {
  cloud.check_consistent("wsm::core::transformed");
  Cloud out = cloud;
  const Eigen::Matrix3f r = T_new_cloud.linear().cast<float>();
  const Eigen::Vector3d t = T_new_cloud.translation();
  for (Eigen::Vector3f& p : out.positions) {
    if (p.allFinite()) p = (T_new_cloud.linear() * p.cast<double>() + t).cast<float>();
  }
  for (Eigen::Vector3f& n : out.normals) {
    if (n.allFinite()) n = r * n;
  }
  out.T_cloud_sensor = T_new_cloud * cloud.T_cloud_sensor;
  return out;
}

}  // namespace wsm::core
