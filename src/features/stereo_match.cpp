// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/core/organized_normals.h"
#include "wsm/features/keypoints.h"

namespace wsm::features {

namespace {

void check(const KeypointSet& left, const KeypointSet& right, const core::PinholeCamera& camera, double baseline_m,
           const StereoMatchParams& p, const core::Cloud* dense) {
  constexpr const char* where = "wsm::features::match_stereo";
  left.check_consistent(where);
  right.check_consistent(where);
  camera.validate(where);
  if (!std::isfinite(baseline_m) || !(baseline_m > 0)) {
    throw std::invalid_argument(core::format_message(where, "baseline_m must be finite and > 0 (got ", baseline_m, ")"));
  }
  if (!(p.min_depth_m > 0) || !(p.max_depth_m > p.min_depth_m) || !std::isfinite(p.max_depth_m) ||
      !(p.max_row_error_px >= 0) || !(p.max_scale_ratio >= 1) || !(p.max_orientation_diff_rad > 0) ||
      !(p.ratio > 0 && p.ratio <= 1) || !(p.max_descriptor_distance > 0) || !(p.max_dense_disparity_diff_px >= 0) || p.normal_step_px < 1) {
    throw std::invalid_argument(core::format_message(
        where, "bad parameters: need 0 < min_depth_m < max_depth_m (got ", p.min_depth_m, ", ", p.max_depth_m,
        "), max_row_error_px >= 0, max_scale_ratio >= 1, orientation > 0, 0 < ratio <= 1"));
  }
  if (dense != nullptr) dense->check_consistent(where);
  if (dense != nullptr && (!dense->is_organized() || static_cast<int>(dense->width) != camera.width ||
                           static_cast<int>(dense->height) != camera.height)) {
    throw std::invalid_argument(core::format_message(where, "the dense cloud must be organized and ", camera.width, "x",
                                                     camera.height, " (got ", dense->width, "x", dense->height, ")"));
  }
}

float angle_diff(float a, float b) {
  float d = std::fabs(a - b);
  d = std::fmod(d, static_cast<float>(2 * std::numbers::pi));
  return std::min(d, static_cast<float>(2 * std::numbers::pi) - d);
}

}  // namespace

KeypointSet match_stereo(const KeypointSet& left, const KeypointSet& right, const core::PinholeCamera& camera,
                         double baseline_m, const StereoMatchParams& p, const core::Cloud* dense) {
  check(left, right, camera, baseline_m, p, dense);
  const double fb = camera.fx * baseline_m;
  const double d_min = fb / p.max_depth_m, d_max = fb / p.min_depth_m;
  const float row_tol = static_cast<float>(p.max_row_error_px);
  const float max_ratio = static_cast<float>(p.max_scale_ratio);
  const float max_angle = static_cast<float>(p.max_orientation_diff_rad);
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  // Right keypoints sorted by row: the candidates of a left keypoint are one contiguous run
  // (the epipolar band), found by binary search.
  // Keypoints with a non-finite pixel or scale (possible in hand-made sets) take no part.
  auto usable = [](const Keypoint3D& k) { return k.pixel.allFinite() && std::isfinite(k.scale) && k.scale > 0; };
  std::vector<std::uint32_t> by_row;
  for (std::uint32_t j = 0; j < right.size(); ++j) {
    if (usable(right.keypoints[j])) by_row.push_back(j);
  }
  std::sort(by_row.begin(), by_row.end(), [&](std::uint32_t a, std::uint32_t b) {
    return right.keypoints[a].pixel.y() < right.keypoints[b].pixel.y() ||
           (right.keypoints[a].pixel.y() == right.keypoints[b].pixel.y() && a < b);
  });
  std::vector<float> rows(by_row.size());
  for (std::size_t k = 0; k < by_row.size(); ++k) rows[k] = right.keypoints[by_row[k]].pixel.y();

  std::vector<std::uint32_t> best_right(left.size(), kNone);
  std::vector<std::uint32_t> best_d2(left.size(), kNone), second_d2(left.size(), kNone);
  // For the mutual check: each right keypoint's nearest left candidate.
  std::vector<std::uint32_t> best_left(right.size(), kNone), best_left_d2(right.size(), kNone);
  for (std::size_t i = 0; i < left.size(); ++i) {
    const Keypoint3D& l = left.keypoints[i];
    if (!usable(l)) continue;
    const auto lo = std::lower_bound(rows.begin(), rows.end(), l.pixel.y() - row_tol) - rows.begin();
    const auto hi = std::upper_bound(rows.begin(), rows.end(), l.pixel.y() + row_tol) - rows.begin();
    for (auto k = lo; k < hi; ++k) {
      const std::uint32_t j = by_row[static_cast<std::size_t>(k)];
      const Keypoint3D& r = right.keypoints[j];
      // Candidates at any disparity compete in the ratio test: a repeated pattern (a tiled
      // print, a row of equal labels) then has two equally good matches and is rejected, even
      // when only one copy lies in the disparity range. The range is applied to the winner.
      const float ratio = l.scale > r.scale ? l.scale / r.scale : r.scale / l.scale;
      if (!(ratio <= max_ratio) || angle_diff(l.orientation_rad, r.orientation_rad) > max_angle) continue;
      const std::uint32_t d2 = descriptor_distance2(left.descriptor(i), right.descriptor(j));
      if (d2 < best_d2[i]) {
        second_d2[i] = best_d2[i];
        best_d2[i] = d2;
        best_right[i] = j;
      } else if (d2 < second_d2[i]) {
        second_d2[i] = d2;
      }
      if (d2 < best_left_d2[j] || (d2 == best_left_d2[j] && i < best_left[j])) {
        best_left_d2[j] = d2;
        best_left[j] = static_cast<std::uint32_t>(i);
      }
    }
  }

  const double ratio2 = p.ratio * p.ratio;
  const double max_d2 = p.max_descriptor_distance * p.max_descriptor_distance;
  KeypointSet out;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const std::uint32_t j = best_right[i];
    if (j == kNone) continue;
    if (second_d2[i] != kNone && !(static_cast<double>(best_d2[i]) < ratio2 * static_cast<double>(second_d2[i]))) {
      continue;
    }
    if (p.mutual && best_left[j] != i) continue;
    if (static_cast<double>(best_d2[i]) > max_d2) continue;
    const Keypoint3D& l = left.keypoints[i];
    const Keypoint3D& r = right.keypoints[j];
    const double d = static_cast<double>(l.pixel.x()) - r.pixel.x();
    if (!(d >= d_min && d <= d_max)) continue;
    // Rows of a rectified pair agree up to detection noise: triangulate at their mean.
    const double v = 0.5 * (static_cast<double>(l.pixel.y()) + r.pixel.y());
    const double z = fb / d;
    Eigen::Vector3f normal = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    if (dense != nullptr) {
      const int u0 = static_cast<int>(std::lround(l.pixel.x())), v0 = static_cast<int>(std::lround(l.pixel.y()));
      if (u0 >= 0 && v0 >= 0 && u0 < camera.width && v0 < camera.height) {
        const Eigen::Vector3f& x = dense->positions[dense->index(u0, v0)];
        if (x.allFinite() && x.z() > 0 && p.max_dense_disparity_diff_px > 0 &&
            std::fabs(fb / x.z() - d) > p.max_dense_disparity_diff_px) {
          continue;  // disparity inconsistent with the dense match: a spurious sparse match
        }
        normal = core::organized_normal(*dense, u0, v0, {.step_px = p.normal_step_px});
      }
    }
    out.push_back(left, i);
    Keypoint3D& o = out.keypoints.back();
    o.disparity = static_cast<float>(d);
    o.position = Eigen::Vector3d((l.pixel.x() - camera.cx) * z / camera.fx, (v - camera.cy) * z / camera.fy, z)
                     .cast<float>();
    o.normal = normal;
    o.metric_scale = static_cast<float>(l.scale * o.position.cast<double>().norm() / camera.fx);
  }
  return out;
}

}  // namespace wsm::features
