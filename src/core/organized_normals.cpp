// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/organized_normals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/parallel.h"

namespace wsm::core {

namespace {

void check(const core::Cloud& cloud, const OrganizedNormalParams& p, const char* where) {
  if (!cloud.is_organized() || p.step_px < 1 || !(p.max_depth_jump_ratio > 0) || p.threads < 0) {
    throw std::invalid_argument(core::format_message(where, "needs an organized cloud, step_px >= 1 (got ", p.step_px,
                                                     ") and max_depth_jump_ratio > 0"));
  }
}

// The triangle fan of seed 001 Fig. 2 around (u, v): the sum of the unit normals of the
// triangles of consecutive neighbours (unit, not area-weighted: on far, quantized depth the
// large triangles spanning a disparity step would dominate); NaN when fewer than two adjacent
// neighbours are on the same surface. A neighbour is on the same surface when it lies within
// max_depth_jump_ratio × range × step of the point: comparing squared lengths, no square roots
// per neighbour (this runs for every sampled point of every RANSAC round).
Eigen::Vector3f fan_normal(const core::Cloud& cloud, int u, int v, const OrganizedNormalParams& p) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height), s = p.step_px;
  const Eigen::Vector3f& x = cloud.positions[cloud.index(u, v)];
  if (!x.allFinite()) return Eigen::Vector3f::Constant(nan);
  const Eigen::Vector3f sensor = cloud.T_cloud_sensor.translation().cast<float>();
  // The 8 neighbours in circular order, so consecutive pairs span the fan's triangles.
  static constexpr int du[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static constexpr int dv[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  const float limit = static_cast<float>(p.max_depth_jump_ratio) * (x - sensor).norm() * static_cast<float>(s);
  const float limit2 = limit * limit;
  Eigen::Vector3f d[8];
  bool ok[8];
  for (int k = 0; k < 8; ++k) {
    const int uu = u + s * du[k], vv = v + s * dv[k];
    ok[k] = false;
    if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
    d[k] = cloud.positions[cloud.index(uu, vv)] - x;
    ok[k] = d[k].squaredNorm() < limit2;  // false for NaN neighbours too
  }
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int k = 0; k < 8; ++k) {
    const int k1 = (k + 1) % 8;
    if (ok[k] && ok[k1]) sum += d[k].cross(d[k1]).normalized();
  }
  const float len = sum.norm();
  if (!(len > 0)) return Eigen::Vector3f::Constant(nan);
  Eigen::Vector3f n = sum / len;
  if (n.dot(sensor - x) < 0) n = -n;  // face the sensor
  return n;
}

}  // namespace

Eigen::Vector3f organized_normal(const core::Cloud& cloud, int u, int v, const OrganizedNormalParams& p) {
  check(cloud, p, "wsm::core::organized_normal");
  if (u < 0 || v < 0 || u >= static_cast<int>(cloud.width) || v >= static_cast<int>(cloud.height)) {
    throw std::invalid_argument(core::format_message("wsm::core::organized_normal", "pixel (", u, ", ", v,
                                                     ") is outside the ", cloud.width, "x", cloud.height, " cloud"));
  }
  return fan_normal(cloud, u, v, p);
}

std::vector<Eigen::Vector3f> organized_normals(const core::Cloud& cloud, const OrganizedNormalParams& p) {
  constexpr const char* where = "wsm::core::organized_normals";
  cloud.check_consistent(where);
  check(cloud, p, where);
  std::vector<Eigen::Vector3f> normals(cloud.size());
  constexpr std::size_t rows_per_chunk = 16;  // each pixel's normal is independent: any split gives the same
  core::parallel_chunks((cloud.height + rows_per_chunk - 1) / rows_per_chunk, p.threads, [&](std::size_t c) {
    for (std::size_t v = c * rows_per_chunk; v < std::min(cloud.height, (c + 1) * rows_per_chunk); ++v) {
      for (std::size_t u = 0; u < cloud.width; ++u) {
        normals[cloud.index(u, v)] = fan_normal(cloud, static_cast<int>(u), static_cast<int>(v), p);
      }
    }
  });
  return normals;
}

}  // namespace wsm::core
